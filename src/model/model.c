/* Building the flattened link tree from parsed bodies, and model utilities. */
#include "model_internal.h"
#include "dynamics/spatial.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern const char so_embedded_model[];

int so_inertia_check(const double I[9], const char *body, const char *file, int line,
                     so_error *err)
{
    double scale = fabs(I[0]) + fabs(I[4]) + fabs(I[8]);
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (fabs(I[3 * i + j] - I[3 * j + i]) > 1e-12 * (scale + 1e-300))
                return so_error_at(err, SO_EINPUT, file, line,
                                   "inertia of body '%s' is not symmetric (I%d%d = %g, I%d%d = %g)",
                                   body, i + 1, j + 1, I[3 * i + j], j + 1, i + 1, I[3 * j + i]);
    /* leading principal minors (Sylvester's criterion) */
    double d1 = I[0];
    double d2 = I[0] * I[4] - I[1] * I[3];
    double d3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) +
                I[2] * (I[3] * I[7] - I[4] * I[6]);
    if (!(d1 > 0.0 && d2 > 0.0 && d3 > 0.0))
        return so_error_at(err, SO_EINPUT, file, line,
                           "inertia of body '%s' is not positive definite (leading minors %g, %g, %g)",
                           body, d1, d2, d3);
    return SO_OK;
}

static void add_inertia(so_model *m, int link, double mass, const double com[3], const double Ic[9])
{
    so_rbi acc, b;
    acc.m = m->link_mass[link];
    v3_copy(m->link_com[link], acc.c);
    memcpy(acc.Ic, m->link_icom[link], sizeof acc.Ic);
    b.m = mass;
    v3_copy(com, b.c);
    memcpy(b.Ic, Ic, sizeof b.Ic);
    rbi_add(&acc, &b);
    m->link_mass[link] = acc.m;
    v3_copy(acc.c, m->link_com[link]);
    memcpy(m->link_icom[link], acc.Ic, sizeof acc.Ic);
}

int so_model_build(so_model *m, const so_model_names *nm, so_error *err)
{
    m->ndof = 0;
    m->total_mass = 0;
    for (int bi = 0; bi < m->nbody; bi++) {
        so_body *b = &m->body[bi];
        int nd = so_joint_ndof(b->joint);
        if (m->ndof + nd > SO_MAX_DOF)
            return so_error_at(err, SO_EINPUT, m->source, b->line,
                               "too many coordinates (at most %d)", SO_MAX_DOF);
        /* parent link and the joint point in its frame */
        int parent;
        double jp[3];
        if (b->inboard < 0) {
            parent = -1;
            v3_copy(b->itj, jp);
        } else {
            parent = m->body_dof[b->inboard];
            v3_add(m->body_offset[b->inboard], b->itj, jp);
        }
        m->total_mass += b->mass;
        b->first_dof = m->ndof;
        if (nd == 0) { /* weld: rigidly part of the parent link */
            double com[3];
            v3_sub(jp, b->btj, com);
            m->body_dof[bi] = parent;
            v3_copy(com, m->body_offset[bi]);
            if (parent >= 0) add_inertia(m, parent, b->mass, com, b->inertia);
            continue;
        }
        int kinds[6];
        double axes[6][3];
        switch (b->joint) {
        case SO_JOINT_PIN: case SO_JOINT_UJOINT: case SO_JOINT_GIMBAL:
            for (int k = 0; k < nd; k++) { kinds[k] = SO_AXIS_ROT; v3_copy(b->axis[k], axes[k]); }
            break;
        case SO_JOINT_SLIDER:
            kinds[0] = SO_AXIS_TRANS; v3_copy(b->axis[0], axes[0]);
            break;
        case SO_JOINT_PLANAR:
            kinds[0] = kinds[1] = SO_AXIS_TRANS; kinds[2] = SO_AXIS_ROT;
            for (int k = 0; k < 3; k++) v3_copy(b->axis[k], axes[k]);
            break;
        case SO_JOINT_CYLINDER:
            kinds[0] = SO_AXIS_TRANS; kinds[1] = SO_AXIS_ROT;
            v3_copy(b->axis[0], axes[0]); v3_copy(b->axis[0], axes[1]);
            break;
        case SO_JOINT_BUSHING:
            for (int k = 0; k < 6; k++) { kinds[k] = k < 3 ? SO_AXIS_TRANS : SO_AXIS_ROT; v3_copy(b->axis[k], axes[k]); }
            break;
        default:
            return so_error_at(err, SO_EINPUT, m->source, b->line, "unsupported joint");
        }
        if (b->joint == SO_JOINT_PLANAR) {
            double c[3];
            v3_cross(axes[0], axes[1], c);
            if (fabs(v3_dot(axes[0], axes[1])) > 1e-9 || fabs(fabs(v3_dot(c, axes[2])) - 1.0) > 1e-9)
                return so_error_at(err, SO_EINPUT, m->source, b->line,
                                   "planar joint of body '%s': the two slider axes must be orthogonal "
                                   "and the pin axis normal to both", b->name);
        }
        for (int k = 0; k < nd; k++) {
            int i = m->ndof++;
            m->dof_parent[i] = k == 0 ? parent : i - 1;
            m->dof_body[i] = bi;
            m->dof_kind[i] = kinds[k];
            v3_copy(axes[k], m->dof_axis[i]);
            if (k == 0) v3_copy(jp, m->dof_offset[i]);
            else memset(m->dof_offset[i], 0, sizeof m->dof_offset[i]);
            m->dof_prescribed[i] = nm->npres[bi] ? nm->pres[bi][k] : SO_PRES_NO;
            if (nm->nnames[bi]) snprintf(m->dof_name[i], SO_NAME_LEN, "%s", nm->names[bi][k]);
            else if (nd == 1) snprintf(m->dof_name[i], SO_NAME_LEN, "%.*s_q", SO_NAME_LEN - 3, b->name);
            else snprintf(m->dof_name[i], SO_NAME_LEN, "%.*s_q%d", SO_NAME_LEN - 4, b->name, k + 1);
            m->link_mass[i] = 0;
            memset(m->link_com[i], 0, sizeof m->link_com[i]);
            memset(m->link_icom[i], 0, sizeof m->link_icom[i]);
        }
        int last = m->ndof - 1;
        double com[3];
        v3_scale(b->btj, -1.0, com);
        add_inertia(m, last, b->mass, com, b->inertia);
        m->body_dof[bi] = last;
        v3_copy(com, m->body_offset[bi]);
    }
    for (int i = 0; i < m->ndof; i++)
        for (int j = 0; j < i; j++)
            if (!strcmp(m->dof_name[i], m->dof_name[j]))
                return so_error_at(err, SO_EINPUT, m->source, m->body[m->dof_body[i]].line,
                                   "coordinate name '%s' used twice", m->dof_name[i]);
    if (m->ndof == 0)
        return so_error_at(err, SO_EINPUT, m->source, 0, "the model has no coordinates");
    /* roles: an importer's, else from the canonical names */
    for (int i = 0; i < m->ndof; i++)
        if (!m->dof_role[i]) m->dof_role[i] = (int)so_role_from_name(m->dof_name[i]);
    so_roles_from_opensim_names(m);
    m->planar = fabs(m->gravity[2]) == 0.0;
    for (int i = 0; i < m->ndof; i++) {
        const double *a = m->dof_axis[i];
        if (m->dof_kind[i] == SO_AXIS_ROT)
            m->planar = m->planar && a[0] == 0.0 && a[1] == 0.0 && fabs(a[2]) == 1.0;
        else
            m->planar = m->planar && a[2] == 0.0;
    }
    m->planar_root = 0;
    if (m->planar && m->ndof >= 3 && m->body[0].joint == SO_JOINT_PLANAR && m->body[0].inboard < 0) {
        static const double ax[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        int ok = 1;
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) ok = ok && m->dof_axis[i][k] == ax[i][k];
        /* nothing may hang on the two massless slider links */
        for (int i = 3; i < m->ndof; i++) ok = ok && m->dof_parent[i] != 0 && m->dof_parent[i] != 1;
        m->planar_root = ok;
    }
    return so_moving_build(m, err);
}

so_model *so_model_read(const char *path, so_error *err)
{
    char *text = NULL;
    size_t n = 0;
    if (so_read_file(path, (size_t)64 << 20, &text, &n, err)) return NULL;
    if (strlen(text) != n) {
        free(text);
        so_error_set(err, SO_EINPUT, "%s: contains NUL bytes: not a text .sd file", path);
        return NULL;
    }
    so_model *m = so_model_parse(text, path, err);
    free(text);
    return m;
}

const char *so_model_default_text(void) { return so_embedded_model; }

so_model *so_model_default(so_error *err)
{
    so_model *m = so_model_parse(so_embedded_model, "leg_model.sd", err);
    if (m) snprintf(m->source, sizeof m->source, "<builtin leg_model.sd>");
    return m;
}

void so_model_free(so_model *m) { free(m); }

int so_model_dof(const so_model *m, const char *name)
{
    for (int i = 0; i < m->ndof; i++)
        if (!strcmp(m->dof_name[i], name)) return i;
    return -1;
}

static const char *const role_names[SO_ROLE_COUNT] = {
    "", "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle", "knee_angle", "ankle_angle"};

const char *so_role_name(so_role r) { return r > 0 && r < SO_ROLE_COUNT ? role_names[r] : ""; }

so_role so_role_from_name(const char *name)
{
    for (int r = 1; r < SO_ROLE_COUNT; r++)
        if (!strcmp(role_names[r], name)) return (so_role)r;
    return SO_ROLE_NONE;
}

int so_model_role_dof(const so_model *m, so_role r)
{
    if (r <= SO_ROLE_NONE || r >= SO_ROLE_COUNT) return -1;
    for (int i = 0; i < m->ndof; i++)
        if (m->dof_role[i] == (int)r) return i;
    return -1;
}

int so_model_body(const so_model *m, const char *name)
{
    for (int i = 0; i < m->nbody; i++)
        if (!strcmp(m->body[i].name, name)) return i;
    return -1;
}

int so_model_write(const so_model *m, const char *path, so_error *err)
{
    so_outfile of;
    int rc = so_file_open(&of, path, err);
    if (rc) return rc;
    FILE *fp = of.fp;
    /* imported models are written exactly (17 digits), so they read back
     * to the same numbers; .sd models keep their 10 */
    int pr = m->note[0] || m->nmoving ? 17 : 10;
    fprintf(fp, "# %s: written by swingopt %s from %s\n", m->name, SO_VERSION, m->source);
    so_comment_lines(fp, m->note);
    fprintf(fp, "gravity = %.*g %.*g %.*g\n", pr, m->gravity[0], pr, m->gravity[1], pr, m->gravity[2]);
    for (int bi = 0; bi < m->nbody; bi++) {
        const so_body *b = &m->body[bi];
        fprintf(fp, "\n");
        so_comment_lines(fp, b->note);
        fprintf(fp, "body = %s inb = %s joint = %s\n", b->name,
                b->inboard < 0 ? "ground" : m->body[b->inboard].name, so_joint_name(b->joint));
        fprintf(fp, "mass = %.*g\n", pr, b->mass);
        fprintf(fp, "inertia = %.*g %.*g %.*g\n          %.*g %.*g %.*g\n          %.*g %.*g %.*g\n",
                pr, b->inertia[0], pr, b->inertia[1], pr, b->inertia[2], pr, b->inertia[3], pr,
                b->inertia[4], pr, b->inertia[5], pr, b->inertia[6], pr, b->inertia[7], pr,
                b->inertia[8]);
        fprintf(fp, "bodytojoint = %.*g %.*g %.*g\n", pr, b->btj[0], pr, b->btj[1], pr, b->btj[2]);
        fprintf(fp, "inbtojoint = %.*g %.*g %.*g\n", pr, b->itj[0], pr, b->itj[1], pr, b->itj[2]);
        for (int k = 0; k < b->naxes; k++)
            fprintf(fp, "pin = %.*g %.*g %.*g\n", pr, b->axis[k][0], pr, b->axis[k][1], pr,
                    b->axis[k][2]);
        int nd = so_joint_ndof(b->joint);
        if (nd > 0) {
            fprintf(fp, "prescribed =");
            for (int k = 0; k < nd; k++) {
                int f = m->dof_prescribed[b->first_dof + k];
                fprintf(fp, " %s", f == SO_PRES_SWITCH ? "?" : f == SO_PRES_YES ? "1" : "0");
            }
            fprintf(fp, "\n#@ names =");
            for (int k = 0; k < nd; k++) fprintf(fp, " %s", m->dof_name[b->first_dof + k]);
            fprintf(fp, "\n");
        }
        so_moving_write(fp, m, bi);
    }
    return so_file_commit(&of, err);
}
