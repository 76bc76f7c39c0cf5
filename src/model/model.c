/* Reading, writing and looking things up in a model. */
#include "model_internal.h"
#include "swingopt/osim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

extern const char so_embedded_model[];

so_model *so_model_read(const char *path, so_error *err)
{
    /* a caller that knows only .sd files still reads an OpenSim model (its
     * right leg; so_model_load chooses the side) */
    size_t len = strlen(path);
    if (len > 5 && !strcasecmp(path + len - 5, ".osim")) return so_model_read_osim(path, 'r', err);
    char *text = NULL;
    size_t n = 0;
    if (so_read_file(path, so_input_limit(SO_INPUT_MODEL), &text, &n, err)) return NULL;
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
    /* an imported model keeps its own names (hip_flexion_r): the canonical
     * name of a role then finds the coordinate with that role */
    return so_model_role_dof(m, so_role_from_name(name));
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
