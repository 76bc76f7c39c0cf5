/* OpenSim storage output and Moco labels: a swingopt inverse table written
 * as .sto is read back with OpenSim's header rules by a small parser here
 * (independent of motion_read.c), names, nRows/nColumns and values checked;
 * Moco state labels map to the model without a column map. */
#include "../files.h"
#include "../tap.h"
#include "swingopt/simulate.h"
#include "swingopt/motion.h"
#include "swingopt/swing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* OpenSim's Storage::parseHeaders: lines up to "endheader"; the key is the
 * text before the first space, tab or '='; version, nRows, nColumns,
 * inDegrees are key=value; a first line that is no key is the name. Then a
 * tab-separated label line and rows. */
typedef struct {
    char name[256];
    int version, nrows, ncols, in_degrees;
    int nlabel;
    char label[64][64];
    int rows;
    double v[2000][32];
} sto_file;

static int parse_sto(const char *path, sto_file *f)
{
    memset(f, 0, sizeof *f);
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[8192];
    int first = 1, ended = 0;
    while (fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0]) continue;
        size_t k = strcspn(line, " \t=");
        char key[64];
        snprintf(key, sizeof key, "%.*s", (int)k, line);
        const char *rest = line + k;
        while (*rest == ' ' || *rest == '\t' || *rest == '=') rest++;
        if (!strcmp(key, "endheader")) { ended = 1; break; }
        else if (!strcmp(key, "version")) f->version = atoi(rest);
        else if (!strcmp(key, "nRows")) f->nrows = atoi(rest);
        else if (!strcmp(key, "nColumns")) f->ncols = atoi(rest);
        else if (!strcmp(key, "inDegrees")) f->in_degrees = !strcmp(rest, "yes");
        else if (first) snprintf(f->name, sizeof f->name, "%.200s", line);
        first = 0;
    }
    if (!ended || !fgets(line, sizeof line, fp)) { fclose(fp); return -2; }
    line[strcspn(line, "\r\n")] = '\0';
    for (char *save = NULL, *tok = strtok_r(line, "\t", &save); tok && f->nlabel < 64;
         tok = strtok_r(NULL, "\t", &save))
        snprintf(f->label[f->nlabel++], 64, "%s", tok);
    while (f->rows < 2000 && fgets(line, sizeof line, fp)) {
        int c = 0;
        for (char *save = NULL, *tok = strtok_r(line, "\t\n", &save); tok && c < 32;
             tok = strtok_r(NULL, "\t\n", &save))
            f->v[f->rows][c++] = strtod(tok, NULL);
        if (c != f->nlabel) { fclose(fp); return -3; }
        f->rows++;
    }
    fclose(fp);
    return 0;
}

static void test_sto(const so_model *m, const char *dir)
{
    so_error err = {0};
    so_traj *s = NULL;
    so_swing_default(m, &s, &err);
    int n = m->ndof;
    double *tau = calloc((size_t)s->n * n, sizeof *tau);
    so_swing_inverse(m, s, tau, &err);
    so_traj with_tau = *s; /* a view: the swing's arrays and these torques */
    with_tau.tau = tau;
    so_motion *mo = so_traj_motion(m, &with_tau, NULL, SO_TRAJ_ALL);
    char path[4200];
    snprintf(path, sizeof path, "%s/inv.sto", dir);
    so_write_opts wo = {SO_FMT_AUTO, 'l'};
    int rc = so_motion_write(path, mo, &wo, &err);
    tap_ok(rc == SO_OK, "write .sto: %s", rc ? err.msg : "ok");
    static sto_file f;
    int prc = parse_sto(path, &f);
    tap_ok(prc == 0 && f.version == 1 && f.in_degrees == 1,
           "parsed with OpenSim's header rules (rc %d): version=%d, inDegrees=%s, name '%s'",
           prc, f.version, f.in_degrees ? "yes" : "no", f.name);
    tap_ok(f.nrows == s->n && f.rows == s->n && f.ncols == mo->ncol && f.nlabel == mo->ncol,
           "nRows=%d (rows %d, want %d), nColumns=%d (labels %d, want %d)", f.nrows, f.rows,
           s->n, f.ncols, f.nlabel, mo->ncol);
    static const char *const want[] = {
        "time", "pelvis_tx", "pelvis_ty", "pelvis_tilt", "hip_flexion_l", "knee_angle_l",
        "ankle_angle_l", "pelvis_tx_vel", "pelvis_ty_vel", "pelvis_tilt_vel",
        "hip_flexion_l_vel", "knee_angle_l_vel", "ankle_angle_l_vel", "pelvis_tx_acc",
        "pelvis_ty_acc", "pelvis_tilt_acc", "hip_flexion_l_acc", "knee_angle_l_acc",
        "ankle_angle_l_acc", "pelvis_tx_force", "pelvis_ty_force", "pelvis_tilt_moment",
        "hip_flexion_l_moment", "knee_angle_l_moment", "ankle_angle_l_moment"};
    int bad = -1;
    for (int c = 0; c < 25 && c < f.nlabel; c++)
        if (strcmp(f.label[c], want[c])) { bad = c; break; }
    tap_ok(f.nlabel == 25 && bad < 0, "OpenSim's names for the left side (%s%s%s)",
           bad < 0 ? "all 25" : f.label[bad], bad < 0 ? "" : " instead of ",
           bad < 0 ? "" : want[bad]);
    double emax = 0;
    for (int r = 0; r < f.rows && r < mo->nrow; r++)
        for (int c = 0; c < mo->ncol; c++) {
            double a = so_motion_get(mo, r, c), b = f.v[r][c];
            emax = fmax(emax, fabs(a - b) / fmax(1.0, fabs(a)));
        }
    tap_ok(emax < 1e-9, "values round trip (max relative difference %.2g, %%.10g printing)",
           emax);
    /* read back by swingopt: same swing, and the torques found by their
     * OpenSim names */
    so_motion *back = NULL;
    so_traj *s2 = NULL;
    so_map_opts mopt = {.side = 'l'};
    rc = so_motion_read(path, NULL, &back, &err);
    if (!rc) rc = so_swing_from_motion(m, back, &mopt, &s2, &err);
    double qmax = 0;
    for (int k = 0; !rc && k < s->n * n; k++) qmax = fmax(qmax, fabs(s->q[k] - s2->q[k]));
    double *tt = NULL, *ta = NULL;
    int nt = 0;
    if (!rc) rc = so_motion_torques(m, back, path, &tt, &ta, &nt, &err);
    double tmax = 0;
    for (int k = 0; !rc && k < s->n * n; k++) tmax = fmax(tmax, fabs(ta[k] - tau[k]));
    tap_ok(rc == SO_OK && qmax < 1e-9 && tmax < 1e-6, "read back as side l: q differs "
           "by %.2g rad, torques by %.2g (%s)", qmax, tmax, rc ? err.msg : "ok");
    free(tt); free(ta);
    so_traj_delete(s2);
    so_motion_free(back);
    /* --format opensim for a .mot; SIMM stays the default there */
    snprintf(path, sizeof path, "%s/inv.mot", dir);
    wo.format = SO_FMT_OPENSIM;
    rc = so_motion_write(path, mo, &wo, &err);
    prc = parse_sto(path, &f);
    tap_ok(rc == SO_OK && prc == 0 && f.version == 1 && f.nrows == s->n,
           ".mot with the OpenSim format has the storage header");
    tap_ok(so_write_format("a/b.mot", NULL) == SO_FMT_SIMM &&
           so_write_format("a/b.sto", NULL) == SO_FMT_OPENSIM,
           "default format: SIMM for .mot, OpenSim for .sto");
    so_motion_free(mo);
    free(tau);
    so_traj_delete(s);
}

static void test_moco(const so_model *m)
{
    so_error err = {0};
    static const char *const coord[] = {"pelvis_tx", "pelvis_ty", "pelvis_tilt",
                                        "hip_flexion_r", "knee_angle_r", "ankle_angle_r"};
    static const char *const joint[] = {"ground_pelvis", "ground_pelvis", "ground_pelvis",
                                        "hip_r", "knee_r", "ankle_r"};
    const char *labels[1 + 3 * 6 + 1];
    char buf[19][96];
    labels[0] = "time";
    for (int i = 0; i < 6; i++) {
        snprintf(buf[i], 96, "/jointset/%s/%s/value", joint[i], coord[i]);
        snprintf(buf[6 + i], 96, "/jointset/%s/%s/speed", joint[i], coord[i]);
        snprintf(buf[12 + i], 96, "/jointset/%s/%s/accel", joint[i], coord[i]);
    }
    snprintf(buf[18], 96, "/forceset/soleus_r/activation");
    for (int k = 0; k < 19; k++) labels[1 + k] = buf[k];
    so_motion *mo = so_motion_create(5, 20, labels);
    snprintf(mo->path, sizeof mo->path, "moco.sto");
    so_column_map map;
    int rc = so_motion_map(m, mo, NULL, &map, &err);
    int ok = rc == SO_OK;
    for (int i = 0; ok && i < 6; i++) {
        int d = so_model_dof(m, i == 2 ? "pelvis_rotation"
                                : i == 3 ? "hip_angle" : i == 4 ? "knee_angle"
                                : i == 5 ? "ankle_angle" : coord[i]);
        ok = d >= 0 && map.q[d] == 1 + i && map.u[d] == 7 + i && map.udot[d] == 13 + i;
    }
    tap_ok(ok, "Moco labels /jointset/<joint>/<coordinate>/value, /speed, /accel map "
           "without --map (%s)", rc ? err.msg : "value, speed, accel columns found");
    char key[128];
    so_label_kind k = so_label_key("/jointset/knee_r/knee_angle_r/speed", 'r', 1, key, sizeof key);
    tap_ok(k == SO_LABEL_SPEED && !strcmp(key, "knee_angle"),
           "matching key of a Moco speed label: %s (kind %d)", key, (int)k);
    k = so_label_key("hip_flexion_r_moment", 'r', 1, key, sizeof key);
    char key2[128];
    so_label_kind k2 = so_label_key("hip_angle_torque", 'r', 0, key2, sizeof key2);
    tap_ok(k == k2 && k == SO_LABEL_FORCE && !strcmp(key, key2),
           "hip_flexion_r_moment and hip_angle_torque have one key (%s)", key);
    k = so_label_key("pelvis_rotation", 'r', 1, key, sizeof key);
    tap_ok(strcmp(key, "pelvis_rotation"), "a 3D table's pelvis_rotation never matches the "
           "planar one (key '%s')", key);
    so_motion_free(mo);
}

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    char dir[256];
    if (!m || !scratch_dir(dir, sizeof dir, "osio")) {
        tap_ok(0, "setup: %s", err.msg);
        return tap_done();
    }
    test_sto(m, dir);
    test_moco(m);
    scratch_remove(dir);
    so_model_free(m);
    return tap_done();
}
