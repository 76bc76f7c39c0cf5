/* Test helpers: trajectories on the heap (freed with so_traj_delete). */
#ifndef SWINGOPT_TEST_TRAJ_UTIL_H
#define SWINGOPT_TEST_TRAJ_UTIL_H

#include "swingopt/traj.h"

#include <stdlib.h>

/* A zeroed n x ndof trajectory without tau, or NULL. */
static inline so_traj *traj_new(int n, int ndof)
{
    so_traj *tr = calloc(1, sizeof *tr);
    if (tr && so_traj_alloc(tr, n, ndof, 0)) { free(tr); return NULL; }
    return tr;
}

/* A deep copy of s, or NULL. */
static inline so_traj *traj_dup(const so_traj *s)
{
    so_traj *tr = calloc(1, sizeof *tr);
    if (tr && so_traj_copy(tr, s)) { free(tr); return NULL; }
    return tr;
}

#endif
