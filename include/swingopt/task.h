/* swingopt: the task layer.  One entry point per task (inverse, forward,
 * passive, track, collocate, prepare) that every driver uses: the command line
 * (swingopt TASK), problem files (swingopt run), sweeps and the lab.
 *
 *     so_task_spec *t = so_task_create(SO_TASK_PASSIVE, model, swing, &err);
 *     so_task_set(t, "free", "hip,knee,ankle", NULL, 0, &err);   // any key of
 *     so_task_set(t, "out", "results/p.mot", NULL, 0, &err);     // the table
 *     so_task_check(t, &err);                 // cross-checks of the options
 *     so_task_result *r;
 *     so_task_run(t, &r, &err);               // the solver
 *     so_task_write(r, &err);                 // out, plot, summary (as set)
 *     so_task_report(r, stdout);              // the text report
 *     so_task_result_free(r);
 *     so_task_free(t);
 *
 * A task's options are declared once, in its table (so_task_options): name
 * (the flag --NAME and the problem-file key), argument, default, help line,
 * group.  The table drives the defaults, the setter, `swingopt TASK --help`,
 * `swingopt run --keys` and the command line's getopt table.
 *
 * A result knows how to summarise itself: so_task_summary (the JSON summary,
 * every key written in one place), so_task_report (the same in words),
 * so_task_metrics (the numbers of a sweep's CSV row), so_task_traj (the
 * trajectory), and for drivers that draw their own figures (the lab) the
 * solver's result of a track or collocate run.
 *
 * Threads: a spec is read-only once checked; many specs may run at once
 * (collocations serialise the Ipopt call only, see collocate.c).  Each run
 * owns its scratch data.  Cancellation: so_task_set_cancel. */
#ifndef SWINGOPT_TASK_H
#define SWINGOPT_TASK_H

#include <stdio.h>

#include "swingopt/common.h"
#include "swingopt/model.h"
#include "swingopt/motion.h"
#include "swingopt/summary.h"
#include "swingopt/swing.h"

#pragma GCC visibility push(default)
#ifdef __cplusplus
extern "C" {
#endif

typedef enum so_task {
    SO_TASK_INVERSE = 0,
    SO_TASK_FORWARD,
    SO_TASK_PASSIVE,
    SO_TASK_TRACK,
    SO_TASK_COLLOCATE,
    SO_TASK_PREPARE,
    SO_TASK_COUNT
} so_task;

const char *so_task_name(so_task t);               /* "inverse", ... */
int so_task_from_name(const char *name, so_task *t); /* 0 ok, -1 unknown */

/* Where an option is accepted. */
enum {
    SO_OPT_CLI = 1,   /* the flag --NAME of swingopt TASK */
    SO_OPT_INI = 2,   /* the key NAME of the task's section of a problem file */
    SO_OPT_BOTH = 3
};

/* One option of a task. */
typedef struct so_task_option {
    const char *key;    /* flag and key name */
    const char *arg;    /* "N", "LIST", ...; NULL: a switch (yes/no in files) */
    int where;          /* SO_OPT_* */
    const char *def;    /* the default as shown to the user, or NULL */
    const char *group;  /* heading in --help ("input and output", ...) */
    const char *help;   /* meaning and unit; '\n' continues the line */
} so_task_option;

/* The option table of task t; returns its length. */
int so_task_options(so_task t, const so_task_option **opts);
/* The option named key in t's table, or NULL. */
const so_task_option *so_task_option_find(so_task t, const char *key);
/* What `swingopt TASK --help` prints before and after the option list. */
const char *so_task_usage(so_task t);
const char *so_task_description(so_task t);
const char *so_task_epilogue(so_task t);
/* Print the help of task t (usage, description, the table by group,
 * epilogue). */
void so_task_print_help(so_task t, FILE *f);
/* Print the problem-file keys of task t ([TASK], KEY = ARG and help, the
 * metrics): swingopt run --keys. */
void so_task_print_keys(so_task t, FILE *f);

/* The metrics of task t's sweep rows, in a fixed order (the CSV columns;
 * dotted names as in the summaries).  Returns the count. */
int so_task_metrics_names(so_task t, const char *const **names);
#define SO_RUN_MAX_METRICS 48

/* Outcome of one run. */
typedef enum so_run_state {
    SO_RUN_OK = 0,            /* converged / finished */
    SO_RUN_NOT_CONVERGED = 1, /* the optimiser stopped early: the best point */
    SO_RUN_FAILED = 2,        /* numerical failure: no result */
    SO_RUN_INTERRUPTED = 3    /* cancelled: the best point so far */
} so_run_state;
const char *so_run_state_name(so_run_state s); /* "ok", "not_converged", ... */

/* ---- a task description ------------------------------------------------ */

typedef struct so_task_spec so_task_spec;

/* A task on model m and swing s with its defaults (m and s must outlive the
 * spec; they are not copied).  NULL with SO_EINPUT if the model lacks what
 * the task needs (names the coordinate).  A task that reads its own data
 * (prepare: so_task_reads_swing is 0) takes s = NULL; the others need s. */
so_task_spec *so_task_create(so_task t, const so_model *m, const so_traj *s, so_error *err);
/* 1 if task t works on a swing given to so_task_create, 0 if it reads its
 * own data (its options name the files). */
int so_task_reads_swing(so_task t);
/* The option naming the data file of a task that reads its own
 * ("kinematics" for prepare), or NULL. */
const char *so_task_data_key(so_task t);
void so_task_free(so_task_spec *t);
/* A spec for planning only (no model, no swing): so_task_set takes its
 * output paths and the files the task reads itself (forward's torques,
 * prepare's kinematics and grf) without reading them and ignores every
 * other key; with so_task_set_data_file, so_task_add_input and
 * so_task_default_outputs, so_task_check_outputs then refuses an output
 * that is an input before any input is parsed.  Never run it. */
so_task_spec *so_task_create_plan(so_task t, so_error *err);

/* Set one option from text (file and line name the source in messages; NULL
 * and 0 for the command line, where messages name --KEY). */
int so_task_set(so_task_spec *t, const char *key, const char *value, const char *file, int line,
                so_error *err);
/* Cross-checks after all options (file: the problem file, or NULL). */
int so_task_check(so_task_spec *t, const char *file, so_error *err);

so_task so_task_kind(const so_task_spec *t);
const so_model *so_task_model(const so_task_spec *t);
const so_traj *so_task_swing(const so_task_spec *t);
/* Output paths: key "out", "plot" (the resolved default: out with .svg),
 * "summary"; NULL when none. */
const char *so_task_output(const so_task_spec *t, const char *key);
/* Defaults of the outputs when none is set (swingopt TASK sets them; a
 * sweep leaves them unset): the table's results/NAME, or with a data file
 * (so_task_set_data_file) results/<stem of the file>/NAME, so runs on
 * different data do not replace each other's results. */
void so_task_default_outputs(so_task_spec *t);
/* The file the swing was read from (NULL or "": the built-in swing), for
 * so_task_default_outputs. */
void so_task_set_data_file(so_task_spec *t, const char *path);

/* A file the driver read for this spec (the model, the data, a problem
 * file; what names it in messages, e.g. "--data"): so_task_run refuses
 * to run when an output is the same file (SO_EINPUT, nothing read or
 * written).  At most 8; SO_EINPUT past that or when too long. */
int so_task_add_input(so_task_spec *t, const char *path, const char *what, so_error *err);
/* Add every input and output of the spec (the files the task reads
 * itself, those of so_task_add_input, out and its companion, plot, the
 * second figure, summary) to plan. */
int so_task_plan(const so_task_spec *t, so_outplan *plan, so_error *err);
/* so_task_plan and so_outplan_check: SO_EINPUT naming both paths when an
 * output is an input or two outputs are one file.  so_task_run calls it
 * first. */
int so_task_check_outputs(const so_task_spec *t, so_error *err);

/* Polled by the solvers; a non-zero return stops the run at its next step
 * and keeps the best point so far (state SO_RUN_INTERRUPTED). */
void so_task_set_cancel(so_task_spec *t, so_cancel_fn cancel, void *user);
/* so_task_run's side-work hook (common.h so_serial_fn; NULL: none), and
 * how many threads the run keeps busy from its start (1 for every task but
 * a passive search with its grid on several threads): with more than one,
 * a caller that has side work to do waits for the hook. */
void so_task_set_serial(so_task_spec *t, so_serial_fn serial, void *user);
int so_task_busy_threads(const so_task_spec *t);
/* Progress lines of long runs (NULL: none). */
void so_task_set_progress(so_task_spec *t, void (*progress)(const char *line, void *user),
                          void *user);
/* The leg whose OpenSim column names --format opensim writes ('r', 'l');
 * for a task that reads its own data also the leg it reads (prepare). */
void so_task_set_side(so_task_spec *t, char side);
/* Column overrides ("q=col,...", as --map) of the files a task reads
 * itself (copied; NULL: none).  The tasks on a given swing ignore it (the
 * swing was read with it).  SO_EINPUT if too long. */
int so_task_set_map(so_task_spec *t, const char *map, so_error *err);
/* A driver that takes the result in memory (the Python module) needs no
 * out: prepare's check then does not ask for --out (default 0). */
void so_task_set_out_optional(so_task_spec *t, int optional);
/* Threads of one run when the option was not given (sweeps: 1). */
void so_task_set_default_threads(so_task_spec *t, int threads);

/* ---- running and results ------------------------------------------------ */

typedef struct so_task_result so_task_result;

/* Run.  SO_OK: *out is a finished result.  SO_ENUMERIC: *out holds the best
 * point (state not converged or interrupted) or, state failed, no
 * trajectory; err says what was tried.  SO_EINPUT: bad options, *out NULL. */
int so_task_run(const so_task_spec *t, so_task_result **out, so_error *err);
void so_task_result_free(so_task_result *r);

so_run_state so_task_state(const so_task_result *r);
const char *so_task_note(const so_task_result *r);   /* why not ok, or "" */
double so_task_wall_seconds(const so_task_result *r);
const so_task_spec *so_task_result_spec(const so_task_result *r);

/* The result's trajectory as a motion table (NULL when failed). */
so_motion *so_task_motion(const so_task_result *r, so_error *err);
/* The result's trajectory (time, q, u, udot, tau; inverse: the swing with
 * its torques; prepare: the swing cut from the trial), owned by r; NULL
 * when failed. */
const so_traj *so_task_traj(const so_task_result *r);
/* The table that so_task_write writes to out (track: the trajectory plus
 * <q>_feedback_torque columns); NULL when failed or out of memory. */
so_motion *so_task_out_motion(const so_task_result *r, so_error *err);
/* The solver's own result (swingopt/track.h, swingopt/collocate.h), owned
 * by r; NULL unless r is a track (collocate) run that did not fail. */
struct so_track_result;
struct so_colloc_result;
const struct so_track_result *so_task_track_result(const so_task_result *r);
const struct so_colloc_result *so_task_colloc_result(const so_task_result *r);
/* The JSON summary (the same for swingopt TASK, swingopt run and the lab). */
int so_task_summary(const so_task_result *r, so_summary *js, so_error *err);
/* The text report of swingopt TASK (stdout). */
void so_task_report(const so_task_result *r, FILE *f);
/* The metrics (so_task_metrics_names order; NaN: none).  Returns the count. */
int so_task_metrics(const so_task_result *r, double *x);
/* The figure of swingopt TASK into path. */
int so_task_plot(const so_task_result *r, const char *path, so_error *err);
/* Write the outputs set in the spec (out and the files a task writes beside
 * it, plot, summary), each to a temporary file first; all are renamed into
 * place when all were written (none appears on failure). */
int so_task_write(const so_task_result *r, so_error *err);
/* The k-th output (from 0) that swingopt TASK reports as written ("wrote
 * PATH"), in the order they are written; NULL past the last. */
const char *so_task_written(const so_task_result *r, int k);

#ifdef __cplusplus
}
#endif
#pragma GCC visibility pop
#endif
