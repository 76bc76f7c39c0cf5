/* Helpers shared by the files of src/motion (not public API). */
#ifndef SWINGOPT_MOTION_INTERNAL_H
#define SWINGOPT_MOTION_INTERNAL_H

#include "swingopt/model.h"
#include "swingopt/motion.h"
#include "swingopt/traj.h"

/* Label carries a derivative suffix (_vel, _acc, _u, _speed, ...). */
int so__label_is_derivative(const char *label);

/* A zeroed trajectory on the heap (no tau), labelled with m's coordinate
 * names if m is not NULL; NULL when out of memory.  so_traj_delete frees. */
so_traj *so__traj_new(int n, int ndof, const so_model *m);
/* Index i of the knot interval [t_i, t_i+1] holding t (n >= 2 knots,
 * increasing); the end intervals outside the knots. */
int so__knot_interval(const double *knots, int n, double t);

#endif
