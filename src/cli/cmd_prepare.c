/* swingopt prepare: filter an inverse-kinematics trial, find one swing in
 * the ground reaction forces, write it as NAME.mot and NAME.dat. */
#include "cli.h"
#include "swingopt/prepare.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *prepare_help =
    "usage: swingopt prepare --kinematics IK.mot (--grf GRF.mot | --events T0,T1)\n"
    "                        --out DIR/NAME.mot [options]\n"
    "\n"
    "Smooth a whole measured trial (positions only, as inverse kinematics gives\n"
    "them), differentiate a cubic spline through the smoothed positions for\n"
    "speeds and accelerations, and cut one swing phase: from toe-off (the foot's\n"
    "vertical ground reaction force falls below the threshold) to heel strike (it\n"
    "rises above it again).  Writes NAME.mot (SIMM motion file: time, q, q_vel,\n"
    "q_acc; angles in degrees) and NAME.dat (the same rows without header) and\n"
    "prints the events used.  Times are those of the trial.\n"
    "\n"
    "Columns map to the model's coordinates by name: SIMM names (pelvis_tx,\n"
    "pelvis_ty, pelvis_rotation, hip_angle, knee_angle, ankle_angle) or OpenSim\n"
    "names for the chosen side (pelvis_tilt, hip_flexion_r, knee_angle_r,\n"
    "ankle_angle_r).  When the file uses OpenSim names, its pelvis_rotation (about\n"
    "the vertical axis) is never taken for the planar pelvis rotation.\n"
    "\n"
    "options:\n"
    "  --kinematics FILE  trial: SIMM .mot, OpenSim .mot/.sto or .dat (required)\n"
    "  --grf FILE         ground reaction forces (OpenSim .mot) for the events\n"
    "  --side r|l         leg whose swing is cut and whose columns are used (r)\n"
    "  --swing K          the K-th complete swing of that leg in the GRF (1)\n"
    "  --events T0,T1     explicit toe-off and heel-strike times (s); no GRF needed\n"
    "  --cutoff HZ        -3 dB frequency of the zero-lag smoother (6; Winter)\n"
    "  --smoother NAME    butterworth: 2nd-order Butterworth forward and backward\n"
    "                     (4th order, zero lag; per-pass cutoff HZ/0.802), then an\n"
    "                     interpolating cubic spline; spline: cubic smoothing\n"
    "                     spline with the same response; opensim: what OpenSim 4's\n"
    "                     Inverse Dynamics tool does to coordinates: pad half the\n"
    "                     record at each end (odd reflection), resample at the\n"
    "                     smallest interval if the times are not uniform, 3rd-order\n"
    "                     Butterworth forward and backward (HZ is OpenSim's\n"
    "                     lowpass_cutoff_frequency_for_coordinates: -3 dB per pass,\n"
    "                     -6 dB in all), then an interpolating natural quintic\n"
    "                     spline (GCVSPL degree 5 with error variance 0, as the tool\n"
    "                     uses it: no cross-validated smoothing) differentiated\n"
    "                     analytically.  Not matched: OpenSim's spline is fitted by\n"
    "                     GCVSPL's iterative solver, ours by a direct banded solve\n"
    "                     (same spline to rounding); OpenSim lowers a cutoff above\n"
    "                     0.49 x the sample rate, swingopt refuses it\n"
    "                     (default butterworth)\n"
    "  --threshold N      vertical force threshold in newtons (20)\n"
    "  --grf-column NAME  vertical force column of that foot (default: for r\n"
    "                     r_ground_force_vy or ground_force_vy, for l\n"
    "                     l_ground_force_vy or 1_ground_force_vy)\n"
    "  --min-phase S      shorter stance/swing phases are threshold noise (0.1)\n"
    "  --rows N           output rows evenly spaced from T0 to T1 inclusive (101);\n"
    "                     0 keeps the trial's own sample times inside [T0, T1]\n"
    "  --map q=col,...    column overrides, e.g. pelvis_rotation=pelvis_tilt\n"
    "  --model FILE.sd    model whose coordinates are prepared (built-in leg)\n"
    "  --summary FILE     JSON summary: events, rows, side, cutoff_hz, ...\n"
    "  --out FILE.mot     output motion file; FILE.dat is written beside it\n"
    "  --quiet            print nothing but errors\n"
    "  --help             this text\n"
    "\n"
    "exit status: 0 success, 1 numerical failure, 2 bad input or usage\n";

static int write_summary(const char *path, const so_prepare_opts *o, const so_prepare_result *r,
                         const char *kin, const char *grf, const char *mot, const char *dat,
                         so_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *ev = cJSON_CreateArray();
    cJSON *found = cJSON_CreateArray();
    if (!root || !ev || !found) {
        cJSON_Delete(root); cJSON_Delete(ev); cJSON_Delete(found);
        return so_error_set(err, SO_ENUMERIC, "out of memory");
    }
    cJSON_AddItemToArray(ev, cJSON_CreateNumber(r->t0));
    cJSON_AddItemToArray(ev, cJSON_CreateNumber(r->t1));
    cJSON_AddItemToObject(root, "events", ev);
    cJSON_AddNumberToObject(root, "duration_s", r->t1 - r->t0);
    cJSON_AddNumberToObject(root, "rows", r->swing->n);
    char side[2] = {o->map.side ? o->map.side : 'r', 0};
    cJSON_AddStringToObject(root, "side", side);
    cJSON_AddNumberToObject(root, "cutoff_hz", o->cutoff_hz);
    cJSON_AddStringToObject(root, "smoother", o->smoother == SO_SMOOTH_SPLINE ? "spline"
                            : o->smoother == SO_SMOOTH_OPENSIM ? "opensim" : "butterworth");
    cJSON_AddNumberToObject(root, "sample_rate_hz", r->fs);
    cJSON_AddStringToObject(root, "kinematics", kin);
    if (o->explicit_events) {
        cJSON_AddStringToObject(root, "events_from", "explicit");
        cJSON_Delete(found);
    } else {
        cJSON_AddStringToObject(root, "events_from", "grf");
        cJSON_AddStringToObject(root, "grf", grf);
        cJSON_AddStringToObject(root, "grf_column", r->grf_label);
        cJSON_AddNumberToObject(root, "threshold_n", o->threshold_n);
        cJSON_AddNumberToObject(root, "swing", r->swing_used);
        for (int k = 0; k < r->found.n; k++) {
            cJSON *pair = cJSON_CreateArray();
            cJSON_AddItemToArray(pair, cJSON_CreateNumber(r->found.t_off[k]));
            cJSON_AddItemToArray(pair, cJSON_CreateNumber(r->found.t_strike[k]));
            cJSON_AddItemToArray(found, pair);
        }
        cJSON_AddItemToObject(root, "swings_found", found);
    }
    cJSON_AddStringToObject(root, "mot", mot);
    cJSON_AddStringToObject(root, "dat", dat);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text) return so_error_set(err, SO_ENUMERIC, "out of memory");
    so_outfile of;
    int rc = so_file_open(&of, path, err);
    if (!rc) {
        fprintf(of.fp, "%s\n", text);
        rc = so_file_commit(&of, err);
    }
    cJSON_free(text);
    return rc;
}

static int parse_events(const char *cmd, const char *s, double *t0, double *t1)
{
    char buf[256];
    if (strlen(s) >= sizeof buf) return cli_usage(cmd, "--events: too long");
    strcpy(buf, s);
    char *comma = strchr(buf, ',');
    if (!comma) return cli_usage(cmd, "--events '%s': expected T0,T1", s);
    *comma = '\0';
    int rc = cli_parse_double(cmd, "--events", buf, t0);
    if (!rc) rc = cli_parse_double(cmd, "--events", comma + 1, t1);
    if (rc) return rc;
    if (!(*t1 > *t0)) return cli_usage(cmd, "--events %s: T1 must be after T0", s);
    return SO_OK;
}

int cmd_prepare(int argc, char **argv)
{
    const char *cmd = "prepare";
    const char *kin_path = NULL, *grf_path = NULL, *out = NULL, *summary = NULL;
    const char *model_path = NULL;
    so_prepare_opts o;
    so_prepare_opts_default(&o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(prepare_help, stdout);
            return SO_OK;
        }
        if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) { cli_quiet = 1; continue; }
        static const char *const valued[] = {
            "--kinematics", "--grf", "--side", "--swing", "--events", "--cutoff",
            "--smoother", "--threshold", "--grf-column", "--min-phase", "--rows", "--map",
            "--model", "--summary", "--out"};
        int known = 0;
        for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++)
            if (!strcmp(a, valued[k])) known = 1;
        if (!known) return cli_usage(cmd, "unknown option '%s'", a);
        if (i + 1 >= argc) return cli_usage(cmd, "%s needs a value", a);
        const char *v = argv[++i];
        int rc = SO_OK;
        if (!strcmp(a, "--kinematics")) kin_path = v;
        else if (!strcmp(a, "--grf")) grf_path = v;
        else if (!strcmp(a, "--out")) out = v;
        else if (!strcmp(a, "--summary")) summary = v;
        else if (!strcmp(a, "--model")) model_path = v;
        else if (!strcmp(a, "--map")) o.map.map = v;
        else if (!strcmp(a, "--grf-column")) o.grf_column = v;
        else if (!strcmp(a, "--side")) {
            if (strcmp(v, "r") && strcmp(v, "l"))
                return cli_usage(cmd, "--side '%s': expected r or l", v);
            o.map.side = v[0];
        } else if (!strcmp(a, "--swing")) {
            rc = cli_parse_int(cmd, a, v, &o.swing);
            if (!rc && o.swing < 1) return cli_usage(cmd, "--swing %d: counted from 1", o.swing);
        } else if (!strcmp(a, "--events")) {
            rc = parse_events(cmd, v, &o.t0, &o.t1);
            o.explicit_events = 1;
        } else if (!strcmp(a, "--cutoff")) {
            rc = cli_parse_double(cmd, a, v, &o.cutoff_hz);
            if (!rc && !(o.cutoff_hz > 0)) return cli_usage(cmd, "--cutoff must be positive");
        } else if (!strcmp(a, "--threshold")) {
            rc = cli_parse_double(cmd, a, v, &o.threshold_n);
        } else if (!strcmp(a, "--min-phase")) {
            rc = cli_parse_double(cmd, a, v, &o.min_phase_s);
            if (!rc && o.min_phase_s < 0) return cli_usage(cmd, "--min-phase must be >= 0");
        } else if (!strcmp(a, "--rows")) {
            rc = cli_parse_int(cmd, a, v, &o.rows);
            if (!rc && o.rows != 0 && (o.rows < 4 || o.rows > 1000000))
                return cli_usage(cmd, "--rows %d: 0, or 4 to 1000000", o.rows);
        } else if (!strcmp(a, "--smoother")) {
            if (!strcmp(v, "butterworth")) o.smoother = SO_SMOOTH_BUTTERWORTH;
            else if (!strcmp(v, "spline")) o.smoother = SO_SMOOTH_SPLINE;
            else if (!strcmp(v, "opensim")) o.smoother = SO_SMOOTH_OPENSIM;
            else return cli_usage(cmd, "--smoother '%s': butterworth, spline or opensim", v);
        }
        if (rc) return rc;
    }
    if (!kin_path) return cli_usage(cmd, "--kinematics FILE is required");
    if (!out) return cli_usage(cmd, "--out DIR/NAME.mot is required");
    if (!grf_path && !o.explicit_events)
        return cli_usage(cmd, "give --grf FILE to find the swing, or --events T0,T1");
    if (grf_path && o.explicit_events)
        return cli_usage(cmd, "--grf and --events exclude each other");
    size_t olen = strlen(out);
    if (olen < 5 || strcmp(out + olen - 4, ".mot") || out[olen - 5] == '/')
        return cli_usage(cmd, "--out '%s': must name a .mot file (NAME.mot)", out);
    char dat[4096], name[256];
    if (olen >= sizeof dat) return cli_usage(cmd, "--out: path too long");
    memcpy(dat, out, olen - 4);
    strcpy(dat + olen - 4, ".dat");
    const char *base = strrchr(out, '/');
    base = base ? base + 1 : out;
    snprintf(name, sizeof name, "%.*s", (int)(strlen(base) - 4), base);
    if (summary && (!strcmp(summary, out) || !strcmp(summary, dat)))
        return cli_usage(cmd, "--summary: same file as an output");

    so_model *m = NULL;
    int rc = cli_load_model(cmd, model_path, o.map.side, &m);
    if (rc) return rc;
    so_error err = {0};
    so_motion *kin = NULL, *grf = NULL;
    so_prepare_result res;
    memset(&res, 0, sizeof res);
    rc = so_motion_read(kin_path, NULL, &kin, &err);
    if (!rc && grf_path) rc = so_motion_read(grf_path, NULL, &grf, &err);
    if (!rc) rc = so_prepare(m, kin, grf, &o, &res, &err);
    if (!rc) rc = so_prepare_write(m, res.swing, name, out, dat, &err);
    if (!rc && summary) rc = write_summary(summary, &o, &res, kin_path, grf_path, out, dat, &err);
    if (rc) {
        so_prepare_result_free(&res);
        so_motion_free(kin);
        so_motion_free(grf);
        so_model_free(m);
        return cli_fail(cmd, &err);
    }
    if (!cli_quiet) {
        const char *sname = o.map.side == 'l' ? "left" : "right";
        if (o.explicit_events) {
            printf("events (given): toe-off %.4f s, heel strike %.4f s, swing %.4f s\n",
                   res.t0, res.t1, res.t1 - res.t0);
        } else {
            printf("%s swings in %s (%s < %g N):\n", sname, grf_path, res.grf_label,
                   o.threshold_n);
            for (int k = 0; k < res.found.n; k++)
                printf("  %d: toe-off %.4f s, heel strike %.4f s, swing %.4f s%s\n", k + 1,
                       res.found.t_off[k], res.found.t_strike[k],
                       res.found.t_strike[k] - res.found.t_off[k],
                       k + 1 == res.swing_used ? "  <- used" : "");
        }
        printf("wrote %s and %s: %d rows, %s smoothing at %g Hz (trial at %.4g Hz)\n", out, dat,
               res.swing->n, o.smoother == SO_SMOOTH_SPLINE ? "spline"
               : o.smoother == SO_SMOOTH_OPENSIM ? "OpenSim (3rd-order IIR, quintic)"
               : "Butterworth",
               o.cutoff_hz, res.fs);
        if (summary) printf("wrote %s\n", summary);
    }
    so_prepare_result_free(&res);
    so_motion_free(kin);
    so_motion_free(grf);
    so_model_free(m);
    return SO_OK;
}
