/* Inside the task layer (src/task): the task description every driver
 * builds (so_task_spec), the result it returns, and the table of one task
 * (so_task_def).  One file task_<name>.c per task defines its table. */
#ifndef SO_TASK_INTERNAL_H
#define SO_TASK_INTERNAL_H

#include "swingopt/collocate.h"
#include "swingopt/ligament.h"
#include "swingopt/options.h"
#include "swingopt/passive.h"
#include "swingopt/prepare.h"
#include "swingopt/simulate.h"
#include "swingopt/summary.h"
#include "swingopt/task.h"
#include "swingopt/track.h"

#define SO_TASK_PATH_MAX 1024

typedef struct so_task_def so_task_def;

/* A file name option into slot (SO_TASK_PATH_MAX bytes): an empty name
 * and one longer than the slot (which would be cut and name another file)
 * are refused, "KEY '': an empty file name" / "KEY: file name too long". */
int so__task_path(char *slot, const char *key, const char *value, const char *file, int line,
                  so_error *err);

/* Torque samples of a motion file's <q>_torque columns. */
typedef struct so_tau_table {
    int n, ndof;
    double *t, *tau;       /* n, n * ndof */
} so_tau_table;

struct so_task_spec {
    so_task task;
    const so_task_def *def;
    const so_model *m;
    const so_traj *s;
    /* forward */
    so_sim_opts sim;
    int fwd_drive;             /* 0 sampled, 1 consistent, 2 torque file */
    so_tau_table fwd_tau;      /* drive 2: owned */
    char fwd_tau_file[SO_TASK_PATH_MAX];
    /* passive */
    so_passive_opts pas;
    int threads_set;           /* threads given (sweeps default to 1) */
    /* track */
    so_track_opts trk;
    /* collocate */
    so_colloc_opts col;
    int verify;
    /* prepare: the options (grf_column and map.map point into the spec) */
    so_prepare_opts prep;
    char prep_kin[SO_TASK_PATH_MAX], prep_grf[SO_TASK_PATH_MAX];
    char prep_grf_column[128];
    /* column overrides of the files a task reads itself (so_task_set_map) */
    char map[SO_TASK_PATH_MAX];
    /* passive moments (forward, passive, collocate) */
    so_ligament_spec ligc;
    so_ligaments lig;
    /* outputs; "" = none */
    char out[SO_TASK_PATH_MAX], summary[SO_TASK_PATH_MAX], plot[SO_TASK_PATH_MAX];
    char plot2[SO_TASK_PATH_MAX]; /* the def's second figure (plot2_key) */
    int plot_none;             /* plot = none given */
    int out_none;              /* out = none given: no trajectory file, not the default */
    int out_optional;          /* so_task_set_out_optional */
    int plan_only;             /* so_task_create_plan: paths only */
    /* stem of the data file (so_task_set_data_file; "" for the built-in
     * swing): the default outputs go to results/<stem>/ */
    char data_stem[256];
    /* the files read by the driver for this spec (model, data, problem):
     * checked against the outputs (so_task_add_input) */
    int ninputs;
    char inputs[8][SO_TASK_PATH_MAX];
    char input_what[8][32];
    so_write_opts wfmt;        /* format of out (side: the data's) */
    /* run control */
    so_cancel_fn cancel;
    void *cancel_user;
    void (*progress)(const char *line, void *user);
    void *progress_user;
    so_serial_fn serial;
    void *serial_user;
};

struct so_task_result {
    const so_task_spec *spec;
    so_run_state state;
    char note[512];
    double wall_seconds;
    /* what the solver returned: the one of the task */
    double *tau;               /* inverse: n * ndof */
    so_traj inv_view;          /* inverse: the swing's arrays with tau */
    so_sim_result sim;         /* forward */
    so_passive_result pas;     /* passive */
    /* passive: the first search ended on a bound of the initial-velocity
     * box, and was run again once in a widened box (task_passive.c) */
    int pas_widened;
    int pas_first_at[SO_MAX_DOF];       /* at_bound_dof of the first search */
    double pas_first_u[SO_MAX_DOF];     /* its answer (rad/s) */
    double pas_lower[SO_MAX_DOF], pas_upper[SO_MAX_DOF]; /* the widened box */
    so_track_result trk;       /* track */
    so_colloc_result col;      /* collocate */
    so_prepare_result prep;    /* prepare */
    double verify_max_dev;     /* collocate --verify (NaN: not run) */
    so_colloc_check chk;       /* collocate --verify: the check (valid when
                                * verify_max_dev is not NaN) */
    so_error run_err;          /* why the solver stopped, if it did not finish */
};

struct so_task_def {
    so_task task;
    const so_task_option *opts;
    int nopts;
    const char *const *metrics;
    int nmetrics;
    const char *usage;         /* first line(s) of --help */
    const char *description;   /* the paragraph(s) after it */
    const char *epilogue;      /* after the options (exit status, ...) */
    const char *default_out;   /* e.g. "results/for_pass_swing.mot" */
    /* the figure when no plot is given: a path, "" for out with .svg, NULL
     * for none */
    const char *default_plot;
    /* defaults of the spec (m, s set); SO_EINPUT if the model lacks what
     * the task needs */
    int (*defaults)(so_task_spec *t, so_error *err);
    /* one key of the table (not out/plot/summary or the ligament keys) */
    int (*set)(so_task_spec *t, const char *key, const char *value, const char *file, int line,
               so_error *err);
    int (*check)(so_task_spec *t, const char *file, so_error *err);
    /* fill r (state, note, the solver's result); return as so_task_run */
    int (*run)(const so_task_spec *t, so_task_result *r, so_error *err);
    /* threads run keeps busy from its start (NULL: 1; so_task_busy_threads) */
    int (*busy_threads)(const so_task_spec *t);
    void (*free_result)(so_task_result *r);
    int (*summary)(const so_task_result *r, so_summary *js, so_error *err);
    void (*report)(const so_task_result *r, FILE *f);
    void (*metrics_of)(const so_task_result *r, double *x);
    so_motion *(*motion)(const so_task_result *r);
    /* NULL: no figure */
    int (*plot)(const so_task_result *r, const char *path, so_error *err);
    /* a second figure under its own output key (NULL: none) */
    const char *plot2_key;
    int (*plot2)(const so_task_result *r, const char *path, so_error *err);
    /* the table written to out when it holds more than the trajectory of
     * so_task_motion (NULL: that trajectory) */
    so_motion *(*out_motion)(const so_task_result *r);
    /* the command reports no 'wrote' line for the summary */
    int silent_summary;
    /* the task reads its own data: so_task_create takes no swing, the
     * command line loads none (no --data) */
    int no_swing;
    /* then the option that names its data file (a problem's "data") */
    const char *data_key;
    /* the task's report names out (and its companion) as written: no
     * 'wrote' line for them */
    int silent_out;
    /* a second file written beside out: out with its extension replaced by
     * this one (".dat"), written by write_out (NULL: none) */
    const char *out_companion_ext;
    /* write out to path and the companion to companion (both temporary
     * names; NULL: so_motion_write of out_motion or motion) */
    int (*write_out)(const so_task_result *r, const char *path, const char *companion,
                     so_error *err);
    /* the --help lines of the inputs the command line parses itself
     * (--side, --map, --model, --quiet; NULL: those of a swing, --data...) */
    const char *inputs_help;
};

extern const so_task_def so_task_inverse_def, so_task_forward_def, so_task_passive_def,
    so_task_track_def, so_task_collocate_def, so_task_prepare_def;
const so_task_def *so_task_def_of(so_task t);

/* The companion path of out (out_companion_ext) into buf (n bytes): 0, or
 * -1 when the task has none, out is unset or the path does not fit. */
int so_task_companion(const so_task_spec *t, char *buf, size_t n);

/* The degree factor of coordinate i (180/pi for rotations, 1 else). */
double so_task_unit(const so_model *m, int i);
/* hip, knee, ankle coordinate indices (by role; -1 where absent). */
void so_task_hka(const so_model *m, int hka[3]);

/* Angle errors of a simulation against the swing (deg): hip, knee, ankle
 * RMS and max, and the RMS over the free (not prescribed) rotations. */
void so_task_sim_metrics(const so_model *m, const so_traj *s, const so_sim_result *res,
                         const int *prescribed, double *err_rms_deg, double rms3[3],
                         double max3[3]);

/* A library check's message starts with the key (as problem files name
 * it); on the command line (file NULL) it names the flag: "--KEY ...".
 * Returns rc. */
int so_task_flag_message(const char *file, int rc, so_error *err);

/* Joint angles of mo (freed here; NULL: out of memory) against the data,
 * labelled label, into path. */
int so_task_plot_angles(const so_task_result *r, so_motion *mo, const char *label, const char *path,
                        so_error *err);

/* Build t->lig from t->ligc for t->m. */
int so_task_lig_finish(so_task_spec *t, const char *file, so_error *err);


/* Table rows shared by several tasks. */
#define SO_TASK_LIG_ROWS(where, where_more)                                                   \
    {"ligament", "knee|none", where, "none", "knee ligament",                                 \
     "passive knee moment that stops hyperextension:\n"                                       \
     "tau = -k exp(s (q - limit)) + (flexion stop) - c u, with the constants of\n"            \
     "Falisse et al. 2019 (J R Soc Interface 16:20190402; from Anderson's\n"                 \
     "1999 dissertation): k 6.09 N m, s 33.94 /rad, limit 0.13 rad (7.45 deg) of\n"          \
     "hyperextension,\n"                                                                      \
     "damping 0.1 N m s/rad (see include/swingopt/ligament.h)"},                              \
    {"ligament-model", "M", where_more, "anderson", "knee ligament",                          \
     "anderson, or riener: the hyperextension term of Riener & Edrich 1999\n"                 \
     "(J Biomech 32:539), k 9.21 N m at limit 0 deg, s 8.59 /rad, no damping"},               \
    {"ligament-k", "NM", where_more, NULL, "knee ligament", "moment at the limit (N m)"},     \
    {"ligament-shape", "PER_RAD", where_more, NULL, "knee ligament", "exponential rate (1/rad)"},   \
    {"ligament-limit", "DEG", where_more, NULL, "knee ligament",                                \
     "hyperextension limit (deg of knee_angle, extension > 0)"},                              \
    {"ligament-damping", "NMS_PER_RAD", where_more, NULL, "knee ligament", "knee damping (N m s/rad)"}

/* The CVODES rows of the tasks that integrate (forward, track); their
 * setters are so_sim_option and so_track_option. */
#define SO_TASK_INTEGRATOR_ROWS                                                               \
    {"rtol", "X", SO_OPT_BOTH, NULL, "integrator", "CVODES relative tolerance (default 1e-8)"}, \
    {"atol", "X", SO_OPT_BOTH, NULL, "integrator", "CVODES absolute tolerance (default 1e-10)"}, \
    {"max-steps", "N", SO_OPT_BOTH, NULL, "integrator",                                       \
     "integrator steps allowed per output interval (200000)"}

#define SO_TASK_OUTPUT_ROWS3(what, plot_what, summary_what)                                   \
    {"out", "FILE.mot", SO_OPT_BOTH, NULL, "input and output", what},                         \
    {"plot", "FILE", SO_OPT_BOTH, NULL, "input and output", plot_what},                       \
    {"summary", "FILE.json", SO_OPT_BOTH, NULL, "input and output", summary_what},           \
    {"format", "simm|opensim", SO_OPT_BOTH, NULL, "input and output",                         \
     "format of --out: SIMM motion file, or OpenSim storage v1 with\n"                        \
     "OpenSim's column names for --side (default: opensim for FILE.sto,\n"                     \
     "else simm)"}
#define SO_TASK_OUTPUT_ROWS(what, plot_what) SO_TASK_OUTPUT_ROWS3(what, plot_what, "JSON summary")

#endif
