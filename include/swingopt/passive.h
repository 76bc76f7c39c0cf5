/* swingopt: the passive swing.  Which initial joint velocities make a leg
 * with zero joint torques follow the measured swing most closely?
 *
 * The pelvis (and, by default, the ankle) follow the data: their q, u and
 * udot are prescribed at every integrator step, as SD/FAST's sdpres and
 * sdpresacc did in the lab.  The free coordinates (hip and knee by default)
 * carry no torque except an optional passive moment (ligament.h).  The
 * initial angles come from the data; the search variables are the initial
 * angular velocities p of the free coordinates.  The objective is
 *
 *   f(p) = sum_i w_i [ (1/N) sum_k e_ik^2  +  w_end e_iN^2 ] / sum_i w_i,
 *   e_ik = q_i,sim(t_k; p) - q_i,data(t_k)    (rad, the N swing samples)
 *
 * (default: w = 1 on every free coordinate, w_end = 0, i.e. the mean square
 * of the hip and knee angle errors over all samples).  Its gradient comes
 * from CVODES forward sensitivities dq/dp of the trajectory (simulate.h), so
 * it is exact to integration tolerance (in the polish the sensitivities
 * pass CVODES's error test at every step; in the local searches, which
 * only lead the polish to a basin's minimum, the steps follow the state
 * alone: so_sim_opts.sens_errcon_off); the same sensitivities give the
 * Gauss-Newton matrix H = (2 / sum w) sum_ik w_i (de_ik/dp)(de_ik/dp)^T.
 *
 * The search, in three stages:
 *   1. global: the objective on a coarse grid over the bounds (loose
 *      tolerance, no sensitivities); the starts are the grid points lower
 *      than all their neighbours (at most max_starts, lowest first), topped
 *      up to min_starts with the lowest remaining points that are not
 *      neighbours of a start (with three free joints the 5-point grid
 *      hides basins);
 *   2. local: from every start, NLopt's local algorithm (LD_SLSQP by
 *      default) at the coarse tolerance; results closer than
 *      minima_merge_tol are one local minimum;
 *   3. polish: the best minimum again at the fine tolerance; if NLopt
 *      stops short of the step test below (its line searches compare
 *      values of f, and the integration noise of f, ~1e-7 of f, can exceed
 *      the decrease of a 1e-4 rad/s step), up to 4 quasi-Newton steps on
 *      the exact gradient alone, p <- p - B^-1 g (B: the Gauss-Newton
 *      matrix, then BFGS updates), from its best point; if they stall above
 *      the test, up to 4 more at rtol/10.  Not after MAXEVAL: a search that
 *      ran out of budget is reported as not converged.
 * With more than 1024 samples, stages 1 and 2 sum f over every k-th sample
 * and the last (at most 256), each weighted by the samples it stands for
 * (the trapezoid rule of the sum above); the polish and the result use
 * every sample, so the answer is the minimum of f itself (all_rows: every
 * sample in every stage).
 * Every local search works in variables z with p = p0 + T z, T = L^-T for
 * the Cholesky factor L of H at its start (full T for algorithms that take
 * linear constraints, which then carry the bounds; the diagonal of H for
 * the others, with box bounds), so the objective's Hessian in z is close to
 * the identity and quasi-Newton methods start with the Gauss-Newton step.
 *
 * Converged means: the polish's NLopt result is a success code (or
 * NLOPT_ROUNDOFF_LIMITED), and the Gauss-Newton step H^-1 g at the best
 * point (projected on the bounds) is below step_tol.  Otherwise the best
 * point is kept and reported as not converged with NLopt's result. */
#ifndef SWINGOPT_PASSIVE_H
#define SWINGOPT_PASSIVE_H

#include "swingopt/ligament.h"
#include "swingopt/simulate.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_PASSIVE_MAX_FREE 4
#define SO_PASSIVE_MAX_MINIMA 32
/* most threads of one search (so_passive_opts.threads) */
#define SO_PASSIVE_MAX_THREADS 64

typedef enum so_passive_global {
    SO_PASSIVE_GLOBAL_GRID = 0,  /* coarse grid, its local minima as starts */
    SO_PASSIVE_GLOBAL_NONE       /* one local search from `start` */
} so_passive_global;

typedef void (*so_progress_fn)(const char *line, void *user);

typedef struct so_passive_opts {
    /* 1: passive coordinate whose initial speed is searched; others follow
     * the swing.  Default: hip_angle, knee_angle. */
    int free[SO_MAX_DOF];
    /* Objective weight of each coordinate's angle error.  Default 1 on the
     * free coordinates, 0 elsewhere (prescribed ones have no error). */
    double weight[SO_MAX_DOF];
    double end_weight;           /* w_end (0) */
    /* Bounds on the initial speeds (rad/s), used where lower < upper.
     * Default +-1000 deg/s (17.45 rad/s), about three times the fastest
     * joint speed of normal swing (knee, ~350 deg/s); beyond it a knee that
     * spins through whole turns gives spurious minima. */
    double lower[SO_MAX_DOF], upper[SO_MAX_DOF];
    /* Start of the local search when there is no global stage (rad/s):
     * used where start_set[i]; else the data's initial speed. */
    int start_set[SO_MAX_DOF];
    double start[SO_MAX_DOF];
    int algorithm;               /* nlopt_algorithm of the local stage
                                  * (NLOPT_LD_SLSQP); LD_* use gradients,
                                  * LN_* do not */
    so_passive_global global;
    int grid;                    /* grid points per free coordinate, 2..101
                                  * (7 for up to 3 free, 5 for 4) */
    int max_starts;              /* grid minima searched at most (3) */
    int min_starts;              /* local searches at least (2 for up to
                                  * 2 free coordinates, else 4) */
    double rtol_grid;            /* CVODES rtol of the grid (1e-3) */
    double rtol_coarse;          /* of the local searches (1e-6) */
    double rtol;                 /* of the polish (1e-8); atol = rtol/100 */
    double xtol_coarse;          /* local searches stop at a Gauss-Newton
                                  * step below this (rad/s) (1e-4) */
    double step_tol;             /* the polish, and the convergence test
                                  * (rad/s) (1e-5 for gradient
                                  * algorithms, 2e-3 for derivative-free
                                  * ones, whose comparisons of f cannot
                                  * resolve less at the integration noise
                                  * of f, ~1e-8 rad^2 at rtol 1e-8) */
    double xtol;                 /* NLopt's own step tolerance in the
                                  * polish (rad/s) (1e-7) */
    double minima_merge_tol;     /* rad/s: one minimum if closer (0.02) */
    int maxeval;                 /* simulations per local search, >= 2
                                  * (50 for gradient algorithms, 200 else) */
    int threads;                 /* grid and local searches, 1..SO_PASSIVE_MAX_THREADS
                                  * (2); any count gives the same result */
    /* 0 (default): the grid and local stages of a swing of more than 1024
     * rows sum the error over every k-th row and the last (at most 1024
     * rows; the polish and the result use every row); 1: every row in
     * every stage (for tests: the reference the subsample is checked
     * against). */
    int all_rows;
    /* SO_PASSIVE_SET_* bits of the options given (so_passive_option sets
     * them; a program that assigns grid, min_starts, maxeval or step_tol
     * directly sets the bit too, or so_passive_resolve_defaults replaces
     * the value by its default). */
    unsigned set;
    /* Extra generalized force (e.g. so_ligament_extra), NULL for none. */
    so_extra_fn extra;
    void *extra_user;
    so_progress_fn progress;     /* progress lines, NULL for none */
    void *progress_user;
    /* Polled before every simulation, from the search threads too
     * (common.h): once it returns non-zero the search stops, keeps the
     * best point found and returns SO_EINTERRUPT.  NULL: never. */
    so_cancel_fn cancel;
    void *cancel_user;
    /* Called before the polish when the grid or the local searches ran in
     * more than one thread (common.h); NULL: never. */
    so_serial_fn serial;
    void *serial_user;
} so_passive_opts;

/* The options whose default depends on others: grid and min_starts on the
 * number of free coordinates, maxeval and step_tol on the algorithm. */
enum {
    SO_PASSIVE_SET_GRID = 1,
    SO_PASSIVE_SET_MIN_STARTS = 2,
    SO_PASSIVE_SET_MAXEVAL = 4,
    SO_PASSIVE_SET_STEP_TOL = 8
};

/* The threads the search keeps busy until its polish: o->threads when
 * the grid stage runs (o->global grid) on more than one, else 1; when it
 * is more than 1, o->serial is called before the polish. */
int so_passive_busy_threads(const so_passive_opts *o);

/* Defaults for model m (free hip_angle and knee_angle, LD_SLSQP): every
 * field holds its value (none means "default" by being 0).  Returns
 * SO_EINPUT if the model lacks hip and knee. */
int so_passive_defaults(const so_model *m, so_passive_opts *o, so_error *err);
/* The defaults that depend on other options (the enum above), for the
 * fields whose bit is not in o->set; the others are left alone.  Idempotent;
 * so_passive calls it on its copy of the options, a caller that reports the
 * options (swingopt passive --help, summaries) may call it after setting
 * them. */
void so_passive_resolve_defaults(so_passive_opts *o);
/* 1 if NLopt algorithm alg uses the gradient (NLopt's LD_* family), 0 if
 * it is derivative-free (LN_*, or not a local algorithm). */
int so_passive_uses_gradient(int alg);

/* Set one option from text, as `swingopt passive --KEY VALUE` and a
 * problem file's [passive] KEY = VALUE take it (swingopt/options.h for the
 * messages; file NULL for the command line).  Keys: free (joint list),
 * weights (Q=W,...), end-weight, algorithm (NLopt name, local), global
 * (grid|none), bounds (LO,HI deg/s, every joint), start (Q=V,... deg/s),
 * grid (2..101), starts (local searches at least: min_starts), max-starts
 * (grid minima searched at most), rtol-grid, rtol-coarse, rtol (each in
 * (0, 0.1)), step-tol, maxeval (>= 2), threads (1..16).  The ligament is
 * set up with ligament.h. */
int so_passive_option(so_passive_opts *o, const so_model *m, const char *key, const char *value,
                      const char *file, int line, so_error *err);

typedef struct so_passive_minimum {
    double p[SO_MAX_DOF];        /* initial speeds (rad/s), free coordinates */
    double objective;            /* f at the coarse tolerance (rad^2), over
                                  * the search's rows (all_rows) */
    int starts;                  /* local searches that ended here */
} so_passive_minimum;

typedef struct so_passive_result {
    int converged;               /* see above */
    int interrupted;             /* stopped by opts.cancel (common.h):
                                  * the best point so far, not converged */
    int nlopt_result;            /* of the polish (nlopt_result) */
    int stopped_by_step;         /* the polish stopped NLopt (FORCED_STOP)
                                  * because the step test was met */
    int gn_steps;                /* quasi-Newton steps after NLopt (0..8) */
    const char *nlopt_result_name; /* e.g. "XTOL_REACHED" */
    char note[256];              /* why not converged, or "" */
    int nfree;
    int free_dof[SO_PASSIVE_MAX_FREE];
    double init_u[SO_MAX_DOF];   /* best initial speeds (rad/s) at free_dof */
    double data_u[SO_MAX_DOF];   /* the data's initial speeds (rad/s) */
    double objective;            /* f at the best point (rad^2) */
    double objective_rms;        /* sqrt(f) (rad) */
    double gradient[SO_MAX_DOF]; /* df/dp at the best point, free coords */
    double newton_step;          /* max |H^-1 g| (rad/s), projected */
    double rms[SO_MAX_DOF], max[SO_MAX_DOF]; /* angle error per coordinate (rad) */
    int at_bound;                /* the best point lies on a bound */
    int at_bound_dof[SO_MAX_DOF];/* +1 on the upper bound, -1 on the lower,
                                  * 0 inside, per coordinate (free ones) */
    double step_tol;             /* the convergence test used (rad/s) */
    int local_searches;          /* local searches run (stage 2, or 1) */
    int local_minima;            /* distinct minima of the local stage */
    so_passive_minimum minima[SO_PASSIVE_MAX_MINIMA]; /* best first */
    int simulations;             /* every CVODES run */
    int sim_grid, sim_local, sim_polish, sim_sens; /* by stage; with sensitivities */
    int grid_points;
    int search_rows;             /* rows the grid and local stages summed
                                  * the error over (all_rows) */
    int grid_minima;             /* grid points lower than all neighbours */
    double rtol_final;           /* tolerance of the result's simulation */
    double wall_seconds;
    so_sim_result sim;           /* the best simulation (fine tolerance) */
} so_passive_result;

/* Run the search.  Returns SO_OK when converged, SO_ENUMERIC when the
 * search stopped early or a simulation failed (res holds the best point
 * found and res->note says why; res->sim is filled if any simulation
 * succeeded), SO_EINTERRUPT when o->cancel returned non-zero (the
 * remaining grid points and NLopt iterations are skipped; res holds the
 * best point so far, simulated at rtol, with interrupted = 1), SO_EINPUT
 * for bad options. */
int so_passive(const so_model *m, const so_traj *swing, const so_passive_opts *o,
               so_passive_result *res, so_error *err);
void so_passive_result_free(so_passive_result *res);

/* What stopped a search, in words, for reports: from the NLopt result's
 * name (nlopt_result_to_string, e.g. "XTOL_REACHED") and whether the
 * search's own Gauss-Newton step test stopped it (NLopt then says
 * FORCED_STOP, which is no failure), e.g. "the Gauss-Newton step fell
 * below --step-tol" or "the change of the initial velocities fell below
 * xtol".  Never NULL; static text (an unknown name is returned as is). */
const char *so_passive_stop_words(const char *nlopt_result_name, int stopped_by_step);

/* The objective and its gradient at one point (for tests and tools):
 * p has model->ndof entries (rad/s), of which those at the free
 * coordinates of o are used; grad (nfree entries, may be NULL: no
 * sensitivities) and H (nfree x nfree, may be NULL) get df/dp and the
 * Gauss-Newton matrix, the free coordinates in model order.  Uses o->rtol.
 * The simulation is returned in sim if not NULL (free it). */
int so_passive_objective(const so_model *m, const so_traj *swing, const so_passive_opts *o,
                         const double *p, double *f, double *grad, double *H,
                         so_sim_result *sim, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
