/* swingopt: problem files.  One INI file describes one run: the model, the
 * data, the task and its options.
 *
 *     [problem]
 *     task  = passive          ; inverse, forward, passive, track, collocate
 *     model = problems/leg_model.sd   ; --model (default: the built-in leg)
 *     data  = data/gait_swing.mot     ; --data  (default: the built-in swing)
 *     side  = r                ; --side
 *     map   = hip_angle=hip_flexion_l ; --map
 *
 *     [model]                  ; optional: another subject, other segments
 *     mass   = 80              ; subject mass (kg): the lab's leg scaled
 *     height = 1.85            ; subject height (m)   (as swingopt model)
 *     calcn.added-mass = 0.5   ; BODY.CHANGE, see so_model_change below
 *
 *     [passive]                ; options of the task, named like the flags
 *     free = hip,knee          ; of `swingopt passive` (--free hip,knee)
 *
 * The task section holds the options of `swingopt TASK` under the names of
 * its flags without the leading "--" (so_task_options lists them; switches
 * take yes/no).  Sections of other tasks are allowed (one file may hold the
 * settings of several tasks; their keys are checked, not used); any other
 * section than problem, model, a task, sweep and plot is SO_EINPUT at its
 * header's line, empty or not.  A few keys exist only in problem files (cli = 0 in the
 * table; e.g. ligament constants).  Relative paths are relative to the
 * current directory, as for the command-line flags.  Lines are at most 200
 * characters (inih's limit); ';' starts a comment anywhere, '#' at the start
 * of a line.  Errors name file:line.
 *
 * Values may hold ${NAME} references to sweep parameters (sweep.h); a
 * problem read on its own must not have any. */
#ifndef SWINGOPT_PROBLEM_H
#define SWINGOPT_PROBLEM_H

#include "swingopt/model.h"
#include "swingopt/motion.h"
#include "swingopt/swing.h"
#include "swingopt/task.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif




typedef struct so_run_result {
    so_run_state state;
    char note[512];           /* why not ok, or "" */
    int nmetric;
    double metric[SO_RUN_MAX_METRICS];  /* in so_task_metrics order; NaN: none */
    so_motion *motion;        /* the trajectory (only if asked for) */
    double wall_seconds;
} so_run_result;

void so_run_result_free(so_run_result *r);

typedef struct so_problem so_problem;

/* Read a problem file.  overrides: n strings "SECTION.KEY=VALUE" applied on
 * top of the file (like editing it), may be NULL.  SO_EINPUT with
 * "file:line: problem" for bad input (unknown section or key, bad value,
 * missing model or data file, ...). */
int so_problem_read(const char *path, const char *const *overrides, int n,
                    so_problem **out, so_error *err);
/* so_problem_read with the outputs of a command line (swingopt run's
 * --out, --summary, --plot: outputs[0..2], each NULL when not given; NULL:
 * none).  They are planned with the file's outputs before the model or
 * the data are parsed, so an output that is also an input is refused
 * first (SO_EINPUT naming both).  They are not set on the spec: the caller
 * sets them (so_task_set on so_problem_spec_mut) with its own messages. */
int so_problem_read_outputs(const char *path, const char *const *overrides, int n,
                            const char *const outputs[3], so_problem **out, so_error *err);
void so_problem_free(so_problem *p);

so_task so_problem_task(const so_problem *p);
const so_model *so_problem_model(const so_problem *p);
/* The swing of the problem; for a task that reads its own data (prepare)
 * an empty one (no rows) whose source is that data file. */
const so_traj *so_problem_swing(const so_problem *p);
/* Output paths given in the task section (out, summary, plot), or NULL. */
const char *so_problem_output(const so_problem *p, const char *key);
/* The task description the problem file built (src/task). */
const so_task_spec *so_problem_spec(const so_problem *p);
so_task_spec *so_problem_spec_mut(so_problem *p);

/* Run the task with library calls only (thread-safe: many problems may run
 * at once; collocations are serialised, since MUMPS inside Ipopt is not
 * thread-safe).  want_motion: fill r->motion.  Returns SO_OK, SO_ENUMERIC
 * (r->state says whether metrics are kept) or SO_EINPUT. */
int so_problem_run(const so_problem *p, int want_motion, so_run_result *r,
                   so_error *err);

/* ---- model variations -------------------------------------------------
 * Copies of a model with one body changed, rebuilt by the model builder (so
 * every derived quantity is consistent).  The [model] section takes them as
 * BODY.CHANGE = VALUE:
 *   mass = KG            new mass, COM and inertia about it unchanged
 *   mass-scale = S       mass times S, inertia times S (same shape, denser)
 *   inertia-scale = S    inertia about the COM times S, mass unchanged
 *   izz = KG_M2          the planar moment of inertia Izz (Ixx, Iyy kept)
 *   added-mass = KG      a point mass at the COM (a weight strapped on the
 *                        segment's centre): mass up, COM and inertia kept
 *   added-mass-at = X Y Z  where that point mass sits, from the COM in body
 *                        axes (m; default 0 0 0).  Off the COM it moves the
 *                        COM and adds its parallel-axis inertia.
 */
typedef enum so_body_change_kind {
    SO_CHANGE_MASS = 0,
    SO_CHANGE_MASS_SCALE,
    SO_CHANGE_INERTIA_SCALE,
    SO_CHANGE_IZZ,
    SO_CHANGE_ADDED_MASS,
    SO_CHANGE_COUNT
} so_body_change_kind;

typedef struct so_body_change {
    int body;                 /* body index */
    so_body_change_kind kind;
    double value;
    double at[3];             /* SO_CHANGE_ADDED_MASS: position from the COM */
} so_body_change;

/* Apply n changes in order to a copy of m.  NULL with SO_EINPUT if a result
 * is not physical (mass <= 0, inertia not positive definite). */
so_model *so_model_change(const so_model *m, const so_body_change *c, int n,
                          so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
