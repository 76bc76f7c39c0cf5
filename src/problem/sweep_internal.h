/* Shared by sweep.c (expansion, the worker pool, resume), sweep_csv.c
 * (result files, merge) and sweep_plot.c. */
#ifndef SWINGOPT_SWEEP_INTERNAL_H
#define SWINGOPT_SWEEP_INTERNAL_H

#include "problem_internal.h"
#include "swingopt/sweep.h"

#include <stdint.h>

#define SO_SWEEP_MAX_PARAMS 16
#define SO_SWEEP_MAX_POINTS 1000000

typedef struct so_sweep_param {
    char name[64];
    int n;
    char **values;            /* n strings */
    int numeric;              /* every value parses as a number */
    const char *file;
    int line;
} so_sweep_param;

struct so_sweep {
    char path[SO_PATH_MAX];
    char name[256];           /* file stem */
    char out[SO_PATH_MAX];    /* default result file */
    so_ptext text;            /* problem entries ([sweep] removed) */
    int nparam;
    so_sweep_param param[SO_SWEEP_MAX_PARAMS];
    int zip;
    int npoints;
    so_task task;
    so_resources *res;
    uint64_t id;
    int nproblem;             /* input[0..nproblem): the problem and base files */
    int ninput;               /* the files read (problem, base, model, data, torques) */
    char **input;             /* "HASH PATH", HASH: FNV-1a 64 of the content, 16 hex */
    char header[512];         /* "# swingopt sweep ...", no newline, no shard */
    char columns[4096];       /* "index,...,note", no newline */
    int ncolumns;
};

/* CSV: the field, quoted if it holds , " or a line break (line breaks
 * become spaces). */
void so_csv_field(const char *in, char *out, size_t n);
/* Split one line (no newline) into at most max fields; returns the count
 * or -1 on a bad quote.  The fields point into buf (a copy). */
int so_csv_split(const char *line, char *buf, size_t bufsz, char **fields, int max);

/* A result file (final CSV, shard CSV or .part journal). */
typedef struct so_csv_rows {
    char header[512];         /* first line, no newline */
    char columns[4096];       /* second line (after any "# input" lines) */
    char *inputs;             /* a journal's "# input HASH PATH" lines, "HASH PATH\n" each (malloc'd) */
    int n, cap;
    int *index;
    char **line;              /* complete lines with the newline */
    long good_bytes;          /* length of the prefix of complete lines */
    int bad_lines;            /* lines skipped (wrong field count, no index) */
} so_csv_rows;

/* Read path; returns SO_OK, -1 if the file does not exist, -2 if it is
 * empty or its header lines are cut short (an interrupted start), SO_EINPUT
 * if it has no header.  Lines without a final newline (an interrupted write) and
 * lines with the wrong number of fields are skipped (counted in bad_lines);
 * ncol <= 0 takes the count from the columns line. */
int so_csv_rows_read(const char *path, int ncol, so_csv_rows *r, so_error *err);
void so_csv_rows_free(so_csv_rows *r);

/* Worker processes (sweep_pool.c; why: see there).  start forks n workers
 * from the calling thread (before any worker thread runs); each computes
 * rows with run(s, i) (the CSV row of point i, malloc'd, NULL: out of
 * memory); failed(s, i, note) makes point i's row as a failed point.
 * point has the worker of slot k compute point i and returns its row
 * (NULL: out of memory, or *interrupted when cancel said stop while it
 * waited: the worker is killed, the point is not done); a worker that dies
 * gives a failed row saying how.  stop ends and reaps the workers. */
typedef char *(*so_sweep_row_fn)(const so_sweep *s, int i);
typedef char *(*so_sweep_failed_fn)(const so_sweep *s, int i, const char *note);
typedef struct so_sweep_procs so_sweep_procs;
so_sweep_procs *so__sweep_procs_start(const so_sweep *s, int n, so_sweep_row_fn run,
                                      so_sweep_failed_fn failed, so_error *err);
char *so__sweep_procs_point(so_sweep_procs *pp, int k, int i, so_cancel_fn cancel, void *cu,
                            int *interrupted);
void so__sweep_procs_stop(so_sweep_procs *pp);

/* [plot] section check (sweep_plot.c), at read time. */
int so_sweep_plot_validate(const so_sweep *s, so_error *err);

#endif
