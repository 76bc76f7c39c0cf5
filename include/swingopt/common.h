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
    SO_EINTERRUPT = 3, /* stopped by SIGINT/SIGTERM; completed work kept */
    SO_EENV = 4        /* the environment: disk full, read-only file system,
                        * permission denied, out of memory, I/O error */
} so_status;

/* What exit status 4 means, as every command's --help says it. */
#define SO_EENV_HELP                                                                     \
    "4 the environment (disk full, read-only file system, permission denied, out of\n" \
    "memory; nothing is written)\n"

/* The status of a failed system call's errno: SO_EENV for ENOSPC, EROFS,
 * EACCES, EPERM, ENOMEM, EDQUOT, EIO, EFBIG, EMFILE, ENFILE; else SO_EINPUT
 * (e.g. ENOENT, ENOTDIR, EISDIR: a bad path). */
int so_errno_status(int e);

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

/* Stage times, for finding where a process's time goes: off unless the
 * environment sets SWINGOPT_PROFILE (to anything but "0"); then each call
 * prints one line to stderr,
 *   swingopt profile: STAGE  wall W ms  cpu C ms  (+dW, +dC)
 * W: wall time since the first call, C: the process's CPU time (all
 * threads; the dynamic loading before main included), d: since the
 * previous call.  The command-line program marks its stages with it. */
void so_profile_mark(const char *stage);

/* A cancellation test polled by long computations: non-zero stops them at
 * their next step (they keep their best point and say so). */
typedef int (*so_cancel_fn)(void *user);

/* Called (once per run) when a computation that has kept several cores
 * busy goes on in one thread (the passive search before its polish), so
 * that the caller can start side work then without slowing the
 * computation (the command line loads the plotter then: issue 17 item 4).
 * From the computing thread. */
typedef void (*so_serial_fn)(void *user);

/* Atomic output: so_file_open creates a temporary file beside path (an
 * unpredictable name ".so-XXXXXX-NAME" made by mkstemps, so never a planted
 * symlink; mode 0666 less the umask) and so_file_commit renames it into
 * place when every byte reached the disk (fflush, fsync, fclose checked);
 * so_file_abort removes it.  No half-written file ever appears under the
 * final name.  An existing path that is not a regular file (/dev/null, a
 * FIFO, a terminal) is written in place (tmp ""), never renamed over.
 * Errors of the environment (disk full, read-only, permission) are
 * SO_EENV, of the path (no such directory, a directory) SO_EINPUT. */
typedef struct so_outfile {
    void *fp;          /* FILE * */
    char path[4096];
    char tmp[4160];    /* "" when written in place */
} so_outfile;
int so_file_open(so_outfile *of, const char *path, so_error *err);
int so_file_commit(so_outfile *of, so_error *err);
void so_file_abort(so_outfile *of);
/* Read a whole file into *text (NUL-terminated; free it) and its length
 * into *len (may be NULL).  max_bytes > 0 refuses larger files.  Errors:
 * SO_EINPUT "PATH: cannot open: REASON" (errno left as the open set it),
 * "PATH: read error" (e.g. a directory), "PATH: file too large";
 * SO_EENV when out of memory.  NUL bytes inside are the caller's
 * business (len tells).  A leading UTF-8 byte-order mark is dropped. */
int so_read_file(const char *path, size_t max_bytes, char **text, size_t *len, so_error *err);
/* The size limits of the readers (bytes): .sd models 64 MiB, motion, GRF
 * and sweep CSV files 512 MiB, problem files 4 MiB.  The environment
 * variable SWINGOPT_MAX_INPUT_MIB (a whole number of MiB, 1..1048576)
 * replaces all of them. */
typedef enum so_input_kind {
    SO_INPUT_MODEL = 0, SO_INPUT_MOTION, SO_INPUT_CSV, SO_INPUT_PROBLEM
} so_input_kind;
size_t so_input_limit(so_input_kind kind);
/* Process-wide overrides set by the command line's global options
 * (--max-input-mib N, --consistency-tol DEG); they win over the
 * environment variables SWINGOPT_MAX_INPUT_MIB and SWINGOPT_CONSISTENCY_TOL.
 * so_set_input_limit_mib: 1..1048576 MiB, 0 removes the override;
 * so_set_consistency_tol: DEG >= 0 (0 turns the check off), a negative
 * value removes the override.  Set them before any thread reads. */
void so_set_input_limit_mib(unsigned long mib);
void so_set_consistency_tol(double deg);
/* The content hash used for sweep identities: FNV-1a 64 of len bytes,
 * continuing from h (start with SO_FNV_START). */
#define SO_FNV_START 1469598103934665603ULL
unsigned long long so_fnv64(unsigned long long h, const void *data, size_t len);
/* A hook told of every file so_read_file reads successfully (this thread
 * only; NULL removes it): used by sweeps to hash what they read. */
typedef void (*so_read_hook_fn)(const char *path, const char *text, size_t len, void *user);
void so_read_hook_set(so_read_hook_fn fn, void *user);
/* "dir/inv_swing.mot" -> "inv_swing" (a leading dot stays: ".mot"). */
void so_path_stem(const char *path, char *out, size_t n);
/* Create the parent directory of path if missing (like mkdir -p). */
int so_make_parent_dirs(const char *path, so_error *err);
/* A new empty temporary file beside path, named DIR/.so-XXXXXX-NAME (the
 * name keeps path's extension, by which writers choose a format), created
 * with O_EXCL (mkstemps) and given mode 0666 & ~umask; its name into tmp
 * (n bytes).  Returns the open descriptor, or -1 with err set. */
int so_temp_beside(const char *path, char *tmp, size_t n, so_error *err);
/* 1 when path exists (following symlinks) and is not a regular file nor a
 * directory: it is written in place (a device, FIFO, socket). */
int so_path_is_special(const char *path);

/* ---- output plans (src/util/outplan.c) ----------------------------------
 * A command lists every file it reads and every file it will write before
 * it reads or computes anything; so_outplan_check refuses an output that is
 * the same file as an input (same device and inode, following symlinks; or,
 * not yet existing, the same canonical directory and name) and two outputs
 * that are the same file.  Then the outputs are staged: each is written
 * under the temporary name so_outplan_stage returns and so_outplan_commit
 * renames all of them into place only when all were written;
 * so_outplan_abort (or so_outplan_free without commit) removes them, so a
 * failure leaves every pre-existing output as it was. */
typedef struct so_outplan so_outplan;
so_outplan *so_outplan_create(void);
/* Removes the staged files not committed. */
void so_outplan_free(so_outplan *p);
/* path (NULL or "" ignored) read by the command; what names it in
 * messages (e.g. "--data"). */
int so_outplan_input(so_outplan *p, const char *path, const char *what, so_error *err);
int so_outplan_output(so_outplan *p, const char *path, const char *what, so_error *err);
/* SO_EINPUT naming both paths when an output is an input or two outputs
 * are one file; SO_EINPUT too for an output that is a directory. */
int so_outplan_check(const so_outplan *p, so_error *err);
/* The name to write output path under (a new temporary file, or path
 * itself when it is a device or FIFO); NULL with err set on failure.
 * path must have been added with so_outplan_output. */
const char *so_outplan_stage(so_outplan *p, const char *path, so_error *err);
/* Rename every staged output into place (SO_EINTERRUPT, nothing renamed,
 * when cancel(user) became non-zero since the plan was created). */
int so_outplan_commit(so_outplan *p, so_error *err);
void so_outplan_abort(so_outplan *p);
/* Put the final names back into a writer's message that names a staged
 * temporary file (err may be NULL). */
void so_outplan_explain(const so_outplan *p, so_error *err);
/* Stop the commit when cancel(user) turns non-zero after this call. */
void so_outplan_set_cancel(so_outplan *p, int (*cancel)(void *), void *user);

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
