/* Collocation internals shared with the tests (not installed, not API). */
#ifndef SWINGOPT_COLLOCATE_INTERNAL_H
#define SWINGOPT_COLLOCATE_INTERNAL_H

#include "swingopt/collocate.h"

/* so_collocate with a deliberately wrong derivative, so a test can show
 * that Ipopt's derivative checker catches one: fault 1 multiplies one
 * Jacobian entry by 1.01, 2 one Hessian entry (and adds 0.01); 0 is
 * so_collocate. */
int so_collocate_with_fault(const so_model *m, const so_traj *sw, const so_colloc_opts *o, int fault,
                            so_colloc_result *res, so_error *err);

/* Read an Ipopt options file as Ipopt does (whitespace-separated "name
 * value" pairs, '#' to the end of the line a comment, a value may be in
 * double quotes): the pairs into opt[k][0..1] (at most max), their count
 * in *n.  SO_EINPUT with file:line for an unreadable file, a name without
 * a value, more than max pairs or an over-long token. */
int so_colloc_read_ipopt_options(const char *path, char (*opt)[2][64], int max, int *n, so_error *err);

#endif
