/* swingopt: motion tables and motion files.
 *
 * A so_motion is a table of named columns as read from a SIMM motion file,
 * an OpenSim .mot/.sto (v1 header) or a headerless .dat.  Values are kept in
 * the file's own units; `in_degrees` says how angles are stored.  The swing
 * (swing.h) converts to SI when it maps columns to model coordinates. */
#ifndef SWINGOPT_MOTION_H
#define SWINGOPT_MOTION_H

#include "swingopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum so_motion_format {
    SO_FMT_AUTO = 0,
    SO_FMT_SIMM,      /* name/datacolumns/datarows/range/endheader */
    SO_FMT_OPENSIM,   /* free text, key=value, endheader, tab labels */
    SO_FMT_DAT        /* no header: time q1..q6 u1..u6 udot1..udot6 */
} so_motion_format;

typedef enum so_units {
    SO_UNITS_AUTO = 0,  /* from the header (inDegrees), else by magnitude */
    SO_UNITS_DEG,
    SO_UNITS_RAD
} so_units;

#define SO_MOTION_WARNING_MAX 9216

typedef struct so_motion {
    char name[256];       /* header "name" or file stem */
    char path[4096];      /* file read from (for messages) */
    so_motion_format format;
    int in_degrees;       /* 1 if angle columns are degrees */
    int nrow, ncol;
    char **label;         /* ncol labels; label[0] is "time" */
    double *v;            /* nrow * ncol, row-major */
    int *line;            /* source line of each row (for messages), or NULL */
    int header_lines;
    char comment[512];    /* extra header text to carry over, may be "" */
    /* what the reader tolerated, one line each (file:line: ...), or "":
     * a header row count (datarows, nRows) that disagrees with the rows
     * found, a repeated last time whose row was dropped.  so_motion_read
     * also prints each line on stderr as "swingopt: warning: ...". */
    char warning[SO_MOTION_WARNING_MAX];
} so_motion;

typedef struct so_motion_read_opts {
    so_motion_format format;  /* SO_FMT_AUTO to detect */
    so_units units;           /* force degrees/radians */
    /* For .dat files: labels to give the columns (NULL: time, the six
     * SIMM q names, <q>_vel, <q>_acc; a file may then have 7, 13 or 19
     * columns, i.e. stop after q or after u).  Units: degrees unless
     * `units` says otherwise. */
    const char *const *dat_labels;
    int dat_nlabels;
} so_motion_read_opts;

/* Read a motion file.  On bad input returns SO_EINPUT with a message
 * naming file:line and the problem (empty file, wrong column count,
 * non-numeric field, NaN/Inf, non-increasing time, too few rows...).
 * Tolerated with a warning (so_motion.warning, printed on stderr): a
 * header row count that disagrees with the rows (the rows found are read),
 * a last row repeating the previous time (dropped).  A time repeated
 * inside the record stays an error: which row is meant is ambiguous. */
int so_motion_read(const char *path, const so_motion_read_opts *opts,
                   so_motion **out, so_error *err);
/* Same, from text in memory (name used in messages). */
int so_motion_parse(const char *text, const char *name,
                    const so_motion_read_opts *opts, so_motion **out,
                    so_error *err);

so_motion *so_motion_create(int nrow, int ncol, const char *const *labels);
void so_motion_free(so_motion *mo);
int so_motion_column(const so_motion *mo, const char *label); /* -1 if none */
static inline double so_motion_get(const so_motion *mo, int row, int col)
{ return mo->v[(size_t)row * (size_t)mo->ncol + (size_t)col]; }
static inline void so_motion_set(so_motion *mo, int row, int col, double x)
{ mo->v[(size_t)row * (size_t)mo->ncol + (size_t)col] = x; }

/* How a motion table is written. */
typedef struct so_write_opts {
    /* SO_FMT_SIMM, SO_FMT_OPENSIM, or SO_FMT_AUTO: OpenSim for a path
     * ending in .sto, SIMM otherwise. */
    so_motion_format format;
    char side;   /* OpenSim names for this side, 'r' or 'l' (0: 'r') */
} so_write_opts;

/* Write a motion table (temporary file renamed into place).
 * SIMM: header name/datacolumns/datarows/range/endheader, a label line,
 * rows; labels as in the table.
 * OpenSim: the storage v1 header of OpenSim's Storage::print (name line,
 * version=1, nRows, nColumns, inDegrees=yes|no, endheader), tab-separated
 * labels and rows; labels renamed to OpenSim's for the side
 * (so_opensim_label: hip_angle -> hip_flexion_r, hip_angle_torque ->
 * hip_flexion_r_moment, pelvis_tx_torque -> pelvis_tx_force, ...); two
 * columns that would get the same name are an error.  o may be NULL
 * (automatic format, right side). */
int so_motion_write(const char *path, const so_motion *mo, const so_write_opts *o,
                    so_error *err);
/* so_motion_write with the automatic format: a SIMM motion file (SIMM and
 * OpenSim both load it), or OpenSim's storage format when path ends in
 * .sto. */
int so_motion_write_simm(const char *path, const so_motion *mo, so_error *err);
/* The format so_motion_write uses for path and o (never SO_FMT_AUTO). */
so_motion_format so_write_format(const char *path, const so_write_opts *o);
/* Headerless .dat (same columns, no header). */
int so_motion_write_dat(const char *path, const so_motion *mo, so_error *err);

/* Is this column an angle (to be converted deg<->rad)?  True for the
 * rotational coordinate names and their _vel/_acc (not _torque, not tx/ty). */
int so_label_is_angle(const char *label);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
