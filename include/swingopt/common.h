/* swingopt: shared status codes and error reporting.
 *
 * Every fallible library call takes an `so_error *` (may be NULL) and returns
 * an so_status.  The message already names the place ("file:line: problem")
 * so the command-line layer only prints it. */
#ifndef SWINGOPT_COMMON_H
#define SWINGOPT_COMMON_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_VERSION "0.1.0"

/* Exit codes of the program are these values. */
typedef enum so_status {
    SO_OK = 0,
    SO_ENUMERIC = 1,   /* integrator / optimiser / factorisation failure */
    SO_EINPUT = 2,     /* bad input file, bad option, usage */
    SO_EINTERRUPT = 3  /* stopped by SIGINT/SIGTERM; completed work kept */
} so_status;

typedef struct so_error {
    int code;          /* an so_status */
    char msg[1024];    /* "file:line: problem" or "problem" */
} so_error;

/* Set err (if not NULL) and return code.  printf-style. */
int so_error_set(so_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Same, with "file:line: " prefixed (line <= 0 omits the line; file NULL
 * omits the prefix). */
int so_error_at(so_error *err, int code, const char *file, int line,
                const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void so_error_clear(so_error *err);

/* Wall clock in seconds (monotonic). */
double so_wall_seconds(void);

/* A cancellation test polled by long computations: non-zero stops them at
 * their next step (they keep their best point and say so). */
typedef int (*so_cancel_fn)(void *user);

/* Atomic output: open "path.tmp.PID" for writing; so_file_commit renames it
 * into place, so_file_abort removes it.  No half-written file ever appears
 * under the final name. */
typedef struct so_outfile {
    void *fp;          /* FILE * */
    char path[4096];
    char tmp[4160];
} so_outfile;
int so_file_open(so_outfile *of, const char *path, so_error *err);
int so_file_commit(so_outfile *of, so_error *err);
void so_file_abort(so_outfile *of);
/* Read a whole file into *text (NUL-terminated; free it) and its length
 * into *len (may be NULL).  max_bytes > 0 refuses larger files.  Errors:
 * SO_EINPUT "PATH: cannot open: REASON" (errno left as the open set it),
 * "PATH: read error" (e.g. a directory), "PATH: file too large";
 * SO_ENUMERIC when out of memory.  NUL bytes inside are the caller's
 * business (len tells). */
int so_read_file(const char *path, size_t max_bytes, char **text, size_t *len, so_error *err);
/* "dir/inv_swing.mot" -> "inv_swing" (a leading dot stays: ".mot"). */
void so_path_stem(const char *path, char *out, size_t n);
/* Create the parent directory of path if missing (like mkdir -p). */
int so_make_parent_dirs(const char *path, so_error *err);

/* Cancellation of a long computation.  A solver whose options hold
 * `so_cancel_fn cancel; void *cancel_user;` calls cancel(cancel_user) at
 * its check points (documented with each solver) and stops when it returns
 * non-zero, keeping what it has, with SO_EINTERRUPT.  NULL: never
 * cancelled.  A solver that runs threads may call it from any of them, so
 * it must be thread-safe (reading an atomic flag is).  The library installs
 * no signal handlers: the command-line program maps SIGINT/SIGTERM to its
 * cancel function (src/cli/interrupt.c). */
typedef int (*so_cancel_fn)(void *user);

/* The process-wide cancel test (NULL: none, the default).  Polled where no
 * options structure carries one: the motion-file readers (every few
 * thousand lines), the lab between and inside its steps, and every task
 * spec created after it is set (so_task_create takes it as its cancel
 * test).  A reader told to stop returns SO_EINTERRUPT "PATH: interrupted
 * while reading".  Writers never poll it: the best result so far is
 * written whole. */
void so_set_cancel(so_cancel_fn fn, void *user);
/* Non-zero when the process-wide test says stop (0 without one). */
int so_cancel_requested(void);
/* The process-wide test itself (fn NULL when none). */
void so_get_cancel(so_cancel_fn *fn, void **user);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
