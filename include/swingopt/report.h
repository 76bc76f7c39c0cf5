/* swingopt: the lab's report, and the names of the lab's steps.
 *
 * The lab (swingopt/lab.h, src/lab) runs its steps and writes, into one
 * directory, each step's motion file(s), figures and a summary STEP.json
 * (the task's own summary, so_task_summary, plus a few keys of the lab's:
 * stick figure, error details, pelvis check, ...), and lab.json listing
 * the steps.  so_lab_report then writes report.md and a self-contained
 * report.html (plots embedded as base64 PNG data URIs) whose numbers are
 * read back from those JSON files: the report never runs anything.
 *
 * The step ids, names and states live here (src/report/lab_steps.c)
 * because both the lab and the report use them; the report layer never
 * calls up into src/lab. */
#ifndef SWINGOPT_REPORT_H
#define SWINGOPT_REPORT_H

#include "swingopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum so_lab_step_id {
    SO_LAB_DATA = 0,
    SO_LAB_MODEL,
    SO_LAB_INVERSE,
    SO_LAB_FORWARD_SAMPLED,
    SO_LAB_FORWARD_CONSISTENT,
    SO_LAB_FORWARD_PRESCRIBED,
    SO_LAB_PASSIVE,
    SO_LAB_PASSIVE_FREE_ANKLE,
    SO_LAB_PASSIVE_LIGAMENT,
    SO_LAB_TRACK,
    SO_LAB_COLLOCATE,
    SO_LAB_NSTEPS
} so_lab_step_id;

typedef enum so_lab_state {
    SO_LAB_OK = 0,
    SO_LAB_NOT_CONVERGED,   /* optimiser stopped early: best point kept */
    SO_LAB_FAILED,          /* numerical failure: no result */
    SO_LAB_SKIPPED          /* needs a step that failed */
} so_lab_state;

const char *so_lab_state_name(so_lab_state s);   /* "ok", "not_converged", ... */
/* Summary file stem of a step ("inverse" -> inverse.json) and its title. */
const char *so_lab_step_name(so_lab_step_id id);
const char *so_lab_step_title(so_lab_step_id id);

/* Write report.md and report.html in dir from dir/lab.json, the step
 * summaries and the plots found there. */
int so_lab_report(const char *dir, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
