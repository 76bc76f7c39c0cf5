/* swingopt: the figure of a direct-collocation result (PLplot): for every
 * free coordinate a torque panel (collocation against the data's inverse
 * dynamics) and an angle panel (collocation against the data), sharing
 * the time axis.  Used by swingopt collocate and swingopt lab. */
#ifndef SWINGOPT_PLOT_COLLOCATE_H
#define SWINGOPT_PLOT_COLLOCATE_H

#include "swingopt/collocate.h"
#include "swingopt/plot.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* The title is title (NULL: "Collocation: minimal torques") with
 * ": NOT CONVERGED (best iterate)" or ": INTERRUPTED (best iterate)"
 * appended when the result did not converge.
 * Size 1000 x (200 + 500 per free coordinate) pixels.  Output format by
 * extension (.png, .svg, .pdf), written atomically. */
int so_plot_collocation(const char *path, const so_model *m, const so_colloc_result *r,
                        const char *title, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
