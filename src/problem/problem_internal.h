/* Shared inside src/problem: the parsed entries of problem files, ${NAME}
 * substitution, the cache of models and swings shared by many problems, and
 * the per-task definitions (option setter, run). */
#ifndef SWINGOPT_PROBLEM_INTERNAL_H
#define SWINGOPT_PROBLEM_INTERNAL_H

#include "swingopt/collocate.h"
#include "swingopt/ligament.h"
#include "swingopt/passive.h"
#include "swingopt/problem.h"
#include "swingopt/simulate.h"
#include "swingopt/options.h"
#include "swingopt/track.h"

#include <stddef.h>

#define SO_PATH_MAX 1024
#define SO_VALUE_MAX 1024

/* ---- entries of INI files ------------------------------------------------ */

typedef struct so_entry {
    char section[64];
    char key[128];
    char value[SO_VALUE_MAX];
    const char *file;      /* owned by the so_ptext */
    int line;
} so_entry;

typedef struct so_ptext {
    so_entry *e;
    int n, cap;
    char *files[16];
    int nfiles;
} so_ptext;

/* Read a file (parse text) and merge its entries into t: an entry with the
 * section and key of an earlier one replaces it (a later file overrides an
 * earlier one); within one file a key may appear only once. */
int so_ptext_read(so_ptext *t, const char *path, so_error *err);
int so_ptext_parse(so_ptext *t, const char *text, const char *name, so_error *err);
/* "SECTION.KEY=VALUE" (command-line override). */
int so_ptext_override(so_ptext *t, const char *assignment, so_error *err);
const so_entry *so_ptext_find(const so_ptext *t, const char *section, const char *key);
void so_ptext_remove_section(so_ptext *t, const char *section);
void so_ptext_free(so_ptext *t);

/* ---- ${NAME} substitution ------------------------------------------------- */

typedef struct so_vars {
    int n;
    const char *const *name;
    const char *const *value;
} so_vars;

/* Copy in to out replacing ${NAME} by its value.  Unknown names, an
 * unterminated ${ or overflow: SO_EINPUT at file:line.  used[i] is set for
 * every variable referenced (may be NULL). */
int so_subst(const char *in, const so_vars *v, char *out, size_t n, const char *file, int line,
             int *used, so_error *err);
/* 1 if the text holds a ${ reference. */
int so_has_ref(const char *s);

/* ---- shared resources ----------------------------------------------------- */

typedef struct so_resources so_resources;
so_resources *so_resources_create(void);
void so_resources_free(so_resources *r);

/* Torque samples of a motion file's <q>_torque columns. */
typedef struct so_tau_table {
    int n, ndof;
    double *t, *tau;       /* n, n * ndof */
} so_tau_table;

/* What a model is made of.  key is the canonical text used as cache key. */
typedef struct so_model_spec {
    char file[SO_PATH_MAX];     /* "" = built-in or scaled */
    int scaled;
    double mass, height;
    int nchange;
    so_body_change change[64];
    char change_name[64][SO_NAME_LEN]; /* body names (resolved when built) */
    const char *where_file[64];
    int where_line[64];
} so_model_spec;

/* The model (built once per distinct spec and shared). */
const so_model *so_res_model(so_resources *r, const so_model_spec *spec, const char *file,
                             int line, so_error *err);
/* The swing of data (NULL: built-in) for model m. */
const so_traj *so_res_swing(so_resources *r, const so_model *m, const char *data, char side,
                             const char *map, const char *file, int line, so_error *err);
const so_tau_table *so_res_tau(so_resources *r, const so_model *m, const char *path,
                               const char *file, int line, so_error *err);

/* ---- the problem ---------------------------------------------------------- */

typedef struct so_task_def so_task_def;

/* Ligament choice shared by forward, passive and collocate (the keys of
 * swingopt passive: ligament, ligament-model, ligament-k, -shape, -limit,
 * -damping). */
struct so_problem {
    so_task task;
    const so_task_def *def;
    char file[SO_PATH_MAX];
    const so_model *m;
    const so_traj *s;
    so_resources *own;         /* resources owned by this problem, or NULL */
    /* forward */
    so_sim_opts sim;
    int fwd_drive;             /* 0 sampled, 1 consistent, 2 torque file */
    const so_tau_table *fwd_tau;
    /* passive */
    so_passive_opts pas;
    int pas_threads_set;       /* threads given (sweeps default to 1) */
    int pas_defaults_rc;       /* so_passive_defaults failed (no hip/knee) */
    /* track */
    so_track_opts trk;
    /* collocate */
    so_colloc_opts col;
    int verify;
    /* passive moments (forward, passive, collocate) */
    so_ligament_spec ligc;
    so_ligaments lig;
    /* outputs (for swingopt run) */
    char out[SO_PATH_MAX], summary[SO_PATH_MAX], plot[SO_PATH_MAX];
    /* scratch for option setters */
    so_resources *res;
};

struct so_task_def {
    so_task task;
    const so_task_option *opts;
    int nopts;
    const char *const *metrics;
    int nmetrics;
    void (*defaults)(so_problem *p);
    /* key is in opts; value already substituted */
    int (*set)(so_problem *p, const char *key, const char *value, const char *file, int line,
               so_error *err);
    /* cross-checks after all keys (file: the problem file) */
    int (*finish)(so_problem *p, so_error *err);
    int (*run)(const so_problem *p, int want_motion, so_run_result *r, so_error *err);
};

extern const so_task_def so_task_inverse_def, so_task_forward_def, so_task_passive_def,
    so_task_track_def, so_task_collocate_def;
const so_task_def *so_task_def_of(so_task t);

/* Build one problem from the entries t with variables v; models and swings
 * come from res (shared).  task_override >= 0 replaces [problem] task. */
int so_problem_build(const so_ptext *t, const so_vars *v, so_resources *res, int task_override,
                     so_problem **out, so_error *err);

/* value parsers: swingopt/options.h (so_opt_*) */

/* Ligament keys: so_ligament_is_key, so_ligament_option (ligament.h). */
/* Build p->lig from p->ligc for p->m. */
int so_lig_finish(so_problem *p, so_error *err);
/* Table rows for the ligament keys (appended by the tasks that take them). */
#define SO_LIG_OPTION_ROWS(cli, cli_more)                                                     \
    {"ligament", "knee|none", cli,                                                            \
     "passive knee moment (ligament.h): exponential hyperextension stop, flexion stop and "   \
     "damping (default none)"},                                                               \
    {"ligament-model", "anderson|riener", cli_more,                                           \
     "ligament constants: Anderson & Pandy via Falisse et al. 2019 (default) or Riener & "    \
     "Edrich 1999"},                                                                          \
    {"ligament-k", "NM", cli_more, "ligament: moment at the hyperextension limit, N m"},      \
    {"ligament-shape", "PER_RAD", cli_more, "ligament: exponential rate, 1/rad"},             \
    {"ligament-limit", "DEG", cli_more, "ligament: hyperextension limit, deg of knee_angle"}, \
    {"ligament-damping", "NMS_PER_RAD", cli_more, "ligament: knee damping, N m s/rad"}

/* Table rows of the output keys (swingopt run writes them only when given;
 * sweeps ignore them). */
#define SO_OUTPUT_ROWS(what)                                                                  \
    {"out", "FILE.mot", 1, "output: " what " (SIMM motion file)"},                            \
    {"summary", "FILE.json", 1, "JSON summary: the task's metrics"},                          \
    {"plot", "FILE", 1, "figure, PNG/SVG/PDF by extension ('none': no plot)"}

/* Output keys out, summary, plot. */
int so_output_set(so_problem *p, const char *key, const char *value);

/* ---- metrics helpers -------------------------------------------------------- */

extern const char *const so_joint3[3]; /* hip_angle, knee_angle, ankle_angle */
void so_metrics_nan(so_run_result *r, int n);
/* Index of a metric by name in the task's list, or -1. */
int so_metric_index(so_task t, const char *name);

/* Angle errors of a simulation against the swing (deg): hip, knee, ankle
 * RMS and max, and the RMS over the free (not prescribed) rotations. */
void so_sim_metrics(const so_model *m, const so_traj *s, const so_sim_result *res,
                    const int *prescribed, double *err_rms_deg, double rms3[3], double max3[3]);

#endif
