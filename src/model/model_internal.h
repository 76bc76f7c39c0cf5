/* The model builder, shared by the .sd parser and the model changers. */
#ifndef SWINGOPT_MODEL_INTERNAL_H
#define SWINGOPT_MODEL_INTERNAL_H

#include "swingopt/model.h"
#include "model/joint.h"

typedef struct so_model_names {
    int npres[SO_MAX_BODIES], nnames[SO_MAX_BODIES];
    int pres[SO_MAX_BODIES][6];
    char names[SO_MAX_BODIES][6][SO_NAME_LEN];
} so_model_names;

/* Symmetric and positive definite, else SO_EINPUT naming file:line. */
int so_inertia_check(const double I[9], const char *body, const char *file, int line,
                     so_error *err);
/* Flatten the parsed bodies into single-axis links (build.c). */
int so_model_build(so_model *m, const so_model_names *nm, so_error *err);

/* Moving joint centres (moving.c): one "#@ translation = ..." annotation
 * of body `body` (its value tokens); the link-tree hook, called by
 * so_model_build; the annotation writer. */
int so_moving_parse(so_model *m, int body, const char *const *tok, int ntok, const char *file,
                    int line, so_error *err);
int so_moving_build(so_model *m, so_error *err);
#include <stdio.h>
void so_moving_write(FILE *fp, const so_model *m, int body);
/* Roles of coordinates still without one that carry OpenSim's gait-model
 * names (pelvis_tilt, hip_flexion_<s>, knee_angle_<s>, ankle_angle_<s>;
 * pelvis_tx/ty are canonical already), so an imported model written as .sd
 * reads back with its roles. */
void so_roles_from_opensim_names(so_model *m);
/* Each line of text as a "# " comment line. */
void so_comment_lines(FILE *fp, const char *text);

#endif
