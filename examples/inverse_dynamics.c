/* Inverse dynamics of a motion file with libswingopt.
 *
 *   cc inverse_dynamics.c $(pkg-config --cflags --libs swingopt) -lm -o inverse_dynamics
 *   ./inverse_dynamics MOTION.mot [MODEL.sd|MODEL.osim]
 *
 * Reads the swing (q, u, udot of every coordinate; SIMM or OpenSim names),
 * the model (the built-in leg when none is given), computes the generalized
 * forces tau = M(q) udot + c(q, u) at every sample by recursive Newton-Euler
 * and prints, for each coordinate, the RMS and the peak of tau with its
 * time.  Exit status 0, or 1 with the library's message. */
#include <swingopt/dynamics.h>
#include <swingopt/model.h>
#include <swingopt/swing.h>
#include <swingopt/traj.h>

#include <math.h>
#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: %s MOTION.mot [MODEL.sd|MODEL.osim]\n", argv[0]);
        return 2;
    }
    so_error err = {0};
    so_model *m = argc == 3 ? so_model_load(argv[2], 'r', &err) : so_model_default(&err);
    if (!m) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    so_traj *s = NULL;
    if (so_swing_read(m, argv[1], NULL, &s, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        so_model_free(m);
        return 1;
    }
    so_data *d = so_data_create(m);
    double sum2[SO_MAX_DOF] = {0}, peak[SO_MAX_DOF] = {0}, t_peak[SO_MAX_DOF] = {0};
    for (int k = 0; k < s->n; k++) {
        double tau[SO_MAX_DOF];
        so_inverse(m, d, &s->q[k * s->ndof], &s->u[k * s->ndof], &s->udot[k * s->ndof], tau);
        for (int i = 0; i < m->ndof; i++) {
            sum2[i] += tau[i] * tau[i];
            if (fabs(tau[i]) > fabs(peak[i])) {
                peak[i] = tau[i];
                t_peak[i] = s->t[k];
            }
        }
    }
    printf("%d samples, %.4f to %.4f s\n", s->n, s->t[0], s->t[s->n - 1]);
    printf("%-16s %12s %12s %10s\n", "coordinate", "RMS", "peak", "at (s)");
    for (int i = 0; i < m->ndof; i++)
        printf("%-16s %12.6f %12.6f %10.4f\n", s->label[i], sqrt(sum2[i] / s->n), peak[i], t_peak[i]);
    so_data_free(d);
    so_traj_delete(s);
    so_model_free(m);
    return 0;
}
