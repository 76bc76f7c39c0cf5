/* swingopt: the whole lab in one run, and its report.
 *
 * so_lab_run runs, in order, every step of Simulation Lab 2 and its
 * stretches on one swing, each step one library call:
 *
 *   data                 the swing: --data FILE, a trial prepared from IK +
 *                        GRF (so_prepare), or the built-in swing; written
 *                        as gait_swing.mot / gait_swing.dat
 *   model                leg_model.sd (so_model_write)
 *   inverse              joint torques and pelvis forces (so_swing_inverse),
 *                        with the Newton-Euler check of the pelvis forces
 *                        (so_com_motion) and the induced accelerations
 *   forward_sampled      forward dynamics with the torques sampled at the
 *                        data and interpolated (the lab's main.c)
 *   forward_consistent   ... with inverse dynamics at every integrator step
 *   forward_prescribed   pelvis and ankle prescribed, sampled hip and knee
 *                        torques (the lab's main_mod.c before the torques
 *                        are switched off)
 *   passive              zero hip and knee torques, initial velocities
 *                        searched (so_passive)
 *   passive_free_ankle   stretch: the ankle free and passive too
 *   passive_ligament     stretch: passive knee ligament moment
 *   track                stretch: feedback tracking of the data (so_track)
 *   collocate            minimal hip/knee torques by collocation
 *                        (so_collocate, checked by so_colloc_verify)
 *
 * Each step writes its motion file(s), plots and a summary STEP.json into
 * the output directory (keys as the matching command's --summary, plus a
 * few more), and lab.json lists the steps.  so_lab_report then writes
 * report.md and a self-contained report.html (plots embedded as base64 PNG
 * data URIs) whose numbers are read back from those JSON files.  A step
 * that fails or does not converge is reported as such; the steps after it
 * still run (those that need its output are skipped). */
#ifndef SWINGOPT_REPORT_H
#define SWINGOPT_REPORT_H

#include "swingopt/passive.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum so_lab_step_id {
    SO_LAB_DATA = 0,
    SO_LAB_MODEL,
    SO_LAB_INVERSE,
    SO_LAB_FORWARD_SAMPLED,
    SO_LAB_FORWARD_CONSISTENT,
    SO_LAB_FORWARD_PRESCRIBED,
    SO_LAB_PASSIVE,
    SO_LAB_PASSIVE_FREE_ANKLE,
    SO_LAB_PASSIVE_LIGAMENT,
    SO_LAB_TRACK,
    SO_LAB_COLLOCATE,
    SO_LAB_NSTEPS
} so_lab_step_id;

typedef enum so_lab_state {
    SO_LAB_OK = 0,
    SO_LAB_NOT_CONVERGED,   /* optimiser stopped early: best point kept */
    SO_LAB_FAILED,          /* numerical failure: no result */
    SO_LAB_SKIPPED          /* needs a step that failed */
} so_lab_state;

const char *so_lab_state_name(so_lab_state s);   /* "ok", "not_converged", ... */
/* Summary file stem of a step ("inverse" -> inverse.json) and its title. */
const char *so_lab_step_name(so_lab_step_id id);
const char *so_lab_step_title(so_lab_step_id id);

typedef struct so_lab_opts {
    const char *out_dir;        /* default "results/lab" */
    const char *model;          /* .sd file; NULL: the built-in leg */
    /* The swing: data (q, u, udot file), or kinematics + grf (an IK trial
     * and its ground reaction forces, prepared with so_prepare's defaults),
     * or neither (the built-in swing). */
    const char *data;
    const char *kinematics, *grf;
    so_map_opts map;            /* side and column overrides */
    int threads;                /* passive search threads (0: its default) */
    so_progress_fn progress;    /* one line per step; NULL for none */
    void *progress_user;
} so_lab_opts;

void so_lab_defaults(so_lab_opts *o);

typedef struct so_lab_step {
    so_lab_state state;
    char message[1024];         /* why it failed / did not converge, or "" */
    double wall_seconds;
} so_lab_step;

typedef struct so_lab_result {
    so_lab_step step[SO_LAB_NSTEPS];
    double wall_seconds;        /* the whole run, report included */
    int report_written;
    char report_md[4200], report_html[4200];
} so_lab_result;

/* Run the lab into o->out_dir (created if missing).  Returns SO_OK if every
 * step is ok, SO_ENUMERIC if any failed or did not converge (the report is
 * still written and says which), SO_EINPUT for unusable input (no data,
 * bad model, unwritable directory: nothing is run then). */
int so_lab_run(const so_lab_opts *o, so_lab_result *res, so_error *err);

/* Write report.md and report.html in dir from dir/lab.json, the step
 * summaries and the plots found there. */
int so_lab_report(const char *dir, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
