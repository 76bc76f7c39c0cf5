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
#include "swingopt/task.h"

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

/* A [section] header as written, with its place (an empty section has no
 * entry, so its header is all there is of it). */
typedef struct so_section {
    char name[64];         /* longer names are cut (no known section is) */
    const char *file;      /* owned by the so_ptext */
    int line;
} so_section;

typedef struct so_ptext {
    so_entry *e;
    int n, cap;
    char *files[16];
    int nfiles;
    so_section *sec;       /* every header of every file read, in order */
    int nsec, capsec;
} so_ptext;

/* Read a file (parse text) and merge its entries into t: an entry with the
 * section and key of an earlier one replaces it (a later file overrides an
 * earlier one); within one file a key may appear only once. */
int so_ptext_read(so_ptext *t, const char *path, so_error *err);
int so_ptext_parse(so_ptext *t, const char *text, const char *name, so_error *err);
/* A file name in an entry read from a problem file in folder dir ("": the
 * working directory) is relative to that folder: e->value becomes
 * dir/value, normalised ("a/../b" -> "b").  Absolute names, values that
 * start with ${ and values that are no file name (builtin, none,
 * consistent, numbers) stay.  SO_EINPUT if the result does not fit. */
int so_entry_resolve_path(so_entry *e, const char *dir);
/* so_ptext_read, then so_entry_resolve_path on the file's entries with
 * its folder: what the problem layer reads files with. */
int so_ptext_read_file(so_ptext *t, const char *path, so_error *err);
/* "SECTION.KEY=VALUE" (command-line override; values are relative to the
 * working directory). */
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

/* What a model is made of.  key is the canonical text used as cache key. */
typedef struct so_model_spec {
    char file[SO_PATH_MAX];     /* "" = built-in or scaled */
    int scaled;
    double mass, height;
    char side;                  /* leg of an .osim file (0 = r) */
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

/* ---- the problem ---------------------------------------------------------- */

/* A problem: the task description (src/task) built from a problem file's
 * entries, with the file it came from. */
struct so_problem {
    so_task task;
    char file[SO_PATH_MAX];
    const so_model *m;
    const so_traj *s;
    so_task_spec *spec;
    so_resources *own;         /* resources owned by this problem, or NULL */
    /* a task that reads its own data (prepare): no swing is loaded; this
     * empty one (no rows, source: the task's data file) stands for it */
    so_traj none;
};

/* Build one problem from the entries t with variables v; models and swings
 * come from res (shared).  task_override >= 0 replaces [problem] task. */
int so_problem_build(const so_ptext *t, const so_vars *v, so_resources *res, int task_override,
                     so_problem **out, so_error *err);

/* Index of a metric by name in the task's list, or -1. */
int so_metric_index(so_task t, const char *name);

#endif
