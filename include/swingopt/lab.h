/* swingopt: the whole lab in one run (swingopt lab), above the task layer.
 *
 * so_lab_run runs, in order, every step of Simulation Lab 2 and its
 * stretches on one swing.  The steps are a table (src/lab/lab.c): most are
 * task descriptions (swingopt/task.h: a task, the options it sets, its
 * motion file) run through so_task_create/set/check/run; data and model
 * are the lab's own:
 *
 *   data                 the swing: --data FILE, a trial prepared from IK +
 *                        GRF (so_prepare), or the built-in swing; written
 *                        as gait_swing.mot / gait_swing.dat
 *   model                leg_model.sd (so_model_write)
 *   inverse              task inverse, with the Newton-Euler check of the
 *                        pelvis forces (so_com_motion) and the induced
 *                        accelerations
 *   forward_sampled      task forward, torques = sampled (the lab's main.c)
 *   forward_consistent   ... torques = consistent
 *   forward_prescribed   ... torques = sampled, pelvis and ankle prescribed
 *                        (the lab's main_mod.c before the torques are off)
 *   passive              task passive (hip and knee free)
 *   passive_free_ankle   stretch: free = hip,knee,ankle
 *   passive_ligament     stretch: ligament = knee
 *   track                stretch: task track, torques = sampled
 *   collocate            task collocate, verify = yes
 *
 * Each step writes its motion file, figures and STEP.json (the task's
 * summary plus the lab's keys), lab.json lists the steps, and
 * so_lab_report (swingopt/report.h) writes the report from those files.  A
 * step that fails or does not converge is reported as such; the steps
 * after it still run (those that need its output are skipped). */
#ifndef SWINGOPT_LAB_H
#define SWINGOPT_LAB_H

#include "swingopt/passive.h"
#include "swingopt/report.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_LAB_MAX_PREPARE 32

typedef struct so_lab_opts {
    const char *out_dir;        /* default "results/lab" */
    const char *model;          /* .sd file; NULL: the built-in leg */
    /* The swing: data (q, u, udot file), or kinematics + grf (an IK trial
     * and its ground reaction forces, prepared with so_prepare's defaults),
     * or neither (the built-in swing). */
    const char *data;
    const char *kinematics, *grf;
    so_map_opts map;            /* side and column overrides */
    const char *threads;        /* passive search threads as text (NULL: the
                                 * task's default), checked by the passive
                                 * task's setter before anything runs */
    so_progress_fn progress;    /* one line per step; NULL for none */
    void *progress_user;
    /* Options of the prepare task for --kinematics (cutoff, smoother,
     * threshold, swing, rows, pad, ...: any key of its table but the
     * input and output files), set on it as given; its summary, in the
     * lab's data step, records them. */
    int nprepare;
    const char *prepare_key[SO_LAB_MAX_PREPARE], *prepare_value[SO_LAB_MAX_PREPARE];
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
 * bad model, bad thread count, unwritable directory: nothing is run then). */
int so_lab_run(const so_lab_opts *o, so_lab_result *res, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
