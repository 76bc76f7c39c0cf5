/* The figure of a collocation result (see plot_collocate.h). */
#include "swingopt/plot_collocate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int so_plot_collocation(const char *path, const so_model *m, const so_colloc_result *r,
                        const char *title, so_error *err)
{
    const int n = r->traj.ndof, P = r->traj.n;
    int nfree = 0;
    for (int i = 0; i < n; i++) nfree += r->free[i] != 0;
    if (!nfree) return so_error_set(err, SO_EINPUT, "%s: no free coordinate to plot", path);
    double *buf = malloc(sizeof(double) * (size_t)P * (size_t)(4 * nfree));
    so_plot_panel *panels = calloc((size_t)(2 * nfree), sizeof *panels);
    so_plot_line *ser = calloc((size_t)(4 * nfree), sizeof *ser);
    char (*titles)[2][160] = calloc((size_t)nfree, sizeof *titles);
    int rc = SO_OK;
    if (!buf || !panels || !ser || !titles) {
        rc = so_error_set(err, SO_EENV, "%s: out of memory", path);
        goto out;
    }
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (!r->free[i]) continue;
        double *tc = buf + (size_t)P * (4 * k), *ti = tc + P, *qc = ti + P, *qd = qc + P;
        const int rot = m->dof_kind[i] == SO_AXIS_ROT;
        const double s = rot ? 180.0 / M_PI : 1.0;
        for (int p = 0; p < P; p++) {
            tc[p] = r->traj.tau[(size_t)p * n + i];
            ti[p] = r->tau_id[(size_t)p * n + i];
            qc[p] = r->traj.q[(size_t)p * n + i] * s;
            qd[p] = r->q_data[(size_t)p * n + i] * s;
        }
        /* the legend is shared by the panels: label the first pair only */
        ser[4 * k + 0] = (so_plot_line){r->traj.t, ti, P, k ? NULL : "data / its inverse dynamics", 0, 3.0};
        ser[4 * k + 1] = (so_plot_line){r->traj.t, tc, P, k ? NULL : "collocation (minimal torque)", 2, 2.2};
        ser[4 * k + 2] = (so_plot_line){r->traj.t, qd, P, NULL, 0, 3.0};
        ser[4 * k + 3] = (so_plot_line){r->traj.t, qc, P, NULL, 2, 2.2};
        snprintf(titles[k][0], sizeof titles[k][0], "%s torque (%s)", m->dof_name[i], rot ? "N m" : "N");
        snprintf(titles[k][1], sizeof titles[k][1], "%s (%s)", m->dof_name[i], rot ? "deg" : "m");
        panels[2 * k] = (so_plot_panel){titles[k][0], "time (s)", rot ? "N m" : "N", ser + 4 * k, 2, 1, 0, 0};
        panels[2 * k + 1] = (so_plot_panel){titles[k][1], "time (s)", rot ? "deg" : "m", ser + 4 * k + 2, 2, 1,
                                            0, 0};
        k++;
    }
    char full[320];
    snprintf(full, sizeof full, "%s%s", title ? title : "Collocation: minimal torques",
             r->converged     ? ""
             : r->interrupted ? ": INTERRUPTED (best iterate)"
                              : ": NOT CONVERGED (best iterate)");
    so_plot_opts po = {0};
    po.title = full;
    po.width = 1000;
    po.height = 200 + 500 * nfree;
    rc = so_plot_panels(path, panels, 2 * nfree, &po, err);
out:
    free(buf);
    free(panels);
    free(ser);
    free(titles);
    return rc;
}
