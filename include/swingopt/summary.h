/* swingopt: summary files (JSON) for results.
 *
 * A so_summary is one JSON object built up by dotted paths:
 *
 *     so_summary *s = so_summary_create();
 *     so_summary_set_string(s, "command", "forward");
 *     so_summary_set_number(s, "rms_error_deg.hip_angle", 0.42);
 *     so_summary_set_joints(s, "peak_torque_Nm", (double[3]){31.0, 12.5, 2.1});
 *     so_summary_write(s, "results/forward.json", &err);
 *
 * A path "a.b.c" creates the objects "a" and "a.b" as needed; setting an
 * existing key replaces its value in place (the key order of the file is the
 * order of first insertion).  Keys cannot contain '.'.  JSON has no NaN or
 * infinity: non-finite numbers are stored and written as null, and read back
 * as NaN.  Finite numbers are written with the fewest digits (15-17) that
 * read back bit-exactly.  Files are written atomically (so_file_open/
 * so_file_commit).
 *
 * A so_summary is not shared between threads; different summaries may be
 * used from different threads at the same time. */
#ifndef SWINGOPT_SUMMARY_H
#define SWINGOPT_SUMMARY_H

#include "swingopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef struct so_summary so_summary;
struct cJSON;

/* The hip, knee and ankle coordinate names used as keys by
 * so_summary_set_joints: "hip_angle", "knee_angle", "ankle_angle". */
extern const char *const so_summary_joint_names[3];

so_summary *so_summary_create(void);            /* NULL if out of memory */
void so_summary_free(so_summary *s);

/* Setters return SO_OK, or SO_EINPUT when the path is empty, has an empty
 * component, or runs through a value that is not an object (message in
 * err).  Out of memory is reported as SO_ENUMERIC. */
int so_summary_set_number(so_summary *s, const char *path, double x, so_error *err);
int so_summary_set_int(so_summary *s, const char *path, long long x, so_error *err);
int so_summary_set_bool(so_summary *s, const char *path, int x, so_error *err);
int so_summary_set_string(so_summary *s, const char *path, const char *str, so_error *err);
int so_summary_set_null(so_summary *s, const char *path, so_error *err);
/* An array of n numbers (non-finite -> null). */
int so_summary_set_array(so_summary *s, const char *path, const double *x, int n,
                         so_error *err);
/* An object {names[0]: x[0], ...}. */
int so_summary_set_named(so_summary *s, const char *path, int n,
                         const char *const *names, const double *x, so_error *err);
/* {"hip_angle": hka[0], "knee_angle": hka[1], "ankle_angle": hka[2]}. */
int so_summary_set_joints(so_summary *s, const char *path, const double hka[3],
                          so_error *err);

/* The root object, for shapes the setters do not cover (arrays of objects).
 * Owned by s. */
struct cJSON *so_summary_root(so_summary *s);

/* Pretty-printed JSON text ending in a newline; free() it.  NULL if out of
 * memory. */
char *so_summary_print(const so_summary *s);
/* Write atomically (parent directories are created). */
int so_summary_write(const so_summary *s, const char *path, so_error *err);

/* Read a JSON file whose top level is an object.  Bad JSON gives SO_EINPUT
 * with "file:line: ..." */
int so_summary_read(const char *path, so_summary **out, so_error *err);
/* Same, from text (name used in messages). */
int so_summary_parse(const char *text, const char *name, so_summary **out,
                     so_error *err);

/* Look up a dotted path.  Returns 1 and sets *x if the value is a number,
 * 0 and sets *x = NaN if it is null, -1 (x untouched) if the path is
 * absent or the value is of another type. */
int so_summary_get_number(const so_summary *s, const char *path, double *x);
/* The string at path, or NULL if absent / not a string.  Owned by s. */
const char *so_summary_get_string(const so_summary *s, const char *path);
/* 1 if the path exists (any type), else 0. */
int so_summary_has(const so_summary *s, const char *path);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
