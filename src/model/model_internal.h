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

#endif
