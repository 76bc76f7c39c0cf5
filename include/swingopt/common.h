/* swingopt: shared status codes and error reporting.
 *
 * Every fallible library call takes an `so_error *` (may be NULL) and returns
 * an so_status.  The message already names the place ("file:line: problem")
 * so the command-line layer only prints it. */
#ifndef SWINGOPT_COMMON_H
#define SWINGOPT_COMMON_H

#include <signal.h>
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

/* Interrupts.  After so_interrupt_install(), SIGINT or SIGTERM sets a
 * process-wide flag (and says so on stderr); a second signal, half a
 * second or more after the first, ends the process at once with exit
 * status SO_EINTERRUPT (one that comes sooner is the same interruption
 * delivered twice, as timeout(1), schedulers and wrapper scripts do by
 * signalling the process and its group).  Long computations poll
 * so_interrupted() (so_passive does: it stops at the next simulation, keeps
 * the best point found and returns SO_EINTERRUPT); the command then writes
 * complete, labelled results and exits with SO_EINTERRUPT (3).  Without
 * so_interrupt_install the flag is only set by so_interrupt_request (tests,
 * or a caller with its own signal handling). */
void so_interrupt_install(void);
/* The same handling, but the first signal sets *flag (and prints message)
 * instead of the flag so_interrupted() reads: for a caller that lets
 * running work finish (swingopt sweep). */
void so_interrupt_install_flag(volatile sig_atomic_t *flag, const char *message);
int so_interrupted(void);
void so_interrupt_request(void);
void so_interrupt_clear(void);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
