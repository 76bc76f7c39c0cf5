/* swingopt command-line layer: each subcommand is one cmd_<name>.c that
 * parses its options, makes one library call and writes the output. */
#ifndef SWINGOPT_CLI_H
#define SWINGOPT_CLI_H

#include <stdio.h>
#include "swingopt/common.h"

#include <getopt.h>
#include "swingopt/model.h"
#include "swingopt/options.h"
#include "swingopt/motion.h"
#include "swingopt/swing.h"

typedef int (*cli_cmd_fn)(int argc, char **argv);

int cmd_model(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_synth(int argc, char **argv);

int cmd_lab(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_compare(int argc, char **argv);

/* Interrupts (interrupt.c).  After cli_interrupt_install, SIGINT or
 * SIGTERM sets a process-wide flag and prints message (NULL: "stopping at
 * the next check, keeping the best result so far"); a second signal, half
 * a second or more after the first, ends the process at once with exit
 * status SO_EINTERRUPT (one that comes sooner is the same interruption
 * delivered twice, as timeout(1), schedulers and wrapper scripts do by
 * signalling the process and its group).  cli_cancelled is the so_cancel_fn
 * (common.h) the commands pass to the solvers: non-zero once the flag is
 * set (user unused).  The command then writes complete, labelled results
 * and exits with SO_EINTERRUPT (3). */
void cli_interrupt_install(const char *message);
int cli_cancelled(void *user);
/* on = 1: the program is in a computation that has written nothing (no
 * output, no temporary file).  0.5 s after a signal that nothing has seen
 * (no call of cli_cancelled returned non-zero: inside a step that polls
 * nothing, e.g. a MUMPS factorisation), or 0.9 s after one that was seen
 * but has not ended the computation, the process ends with SO_EINTERRUPT
 * and a message that nothing was written.  on = 0: writing (or in a part
 * that polls cli_cancelled itself); the signal is left to the command. */
void cli_interrupt_arm(int on);
/* Before a command's first write: disarms (cli_interrupt_arm(0)); when a
 * signal has come, sets err to "interrupted before writing: nothing
 * written" and returns SO_EINTERRUPT, else SO_OK. */
int cli_interrupt_checkpoint(so_error *err);

/* The output plan of a command outside the task layer (swingopt/common.h):
 * cli_plan_begin makes one; cli_plan_io adds an input (out 0) or output
 * (out 1); cli_plan_check checks it (prints the message, frees the plan
 * and returns the exit status on failure; 0 when fine).  All of them take
 * and return rc so calls chain: rc = cli_plan_io(cmd, p, rc, ...). */
so_outplan *cli_plan_begin(void);
int cli_plan_io(so_outplan *p, int rc, int out, const char *path, const char *what, so_error *err);
int cli_plan_check(const char *cmd, so_outplan **p, int rc, so_error *err);
/* The staged name of output path (NULL: error in err). */
const char *cli_plan_stage(so_outplan *p, const char *path, so_error *err);

/* Print "swingopt CMD: message" to stderr and return err->code. */
int cli_fail(const char *cmd, const so_error *err);
/* Usage error: prints the message and a hint to --help, returns 2. */
int cli_usage(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Model from --model FILE or the built-in default; prints errors. */
/* Each line of text with prefix in front. */
void cli_print_lines(FILE *fp, const char *prefix, const char *text);
/* Model from path (.osim: imported for side, 0 = r; its notes on stderr
 * unless --quiet; else an .sd file) or the built-in one (path NULL). */
int cli_load_model(const char *cmd, const char *path, char side, so_model **m);
/* Swing from --data FILE (with --map/--side) or the built-in default. */
int cli_load_swing(const char *cmd, const so_model *m, const char *path,
                   const so_map_opts *map, so_traj **s);

/* The value parsers of swingopt/options.h, named by opt (e.g. "--rtol")
 * and reported as usage errors. */
int cli_parse_double(const char *cmd, const char *opt, const char *s, double *x);
int cli_parse_int(const char *cmd, const char *opt, const char *s, int *x);
/* Parse a comma list of coordinate names into a mask over m's dofs. */
int cli_parse_dof_list(const char *cmd, const char *opt, const so_model *m,
                       const char *list, int *mask);

/* A message from a library option setter (starting with the key) as a
 * usage error about --key; returns SO_EINPUT. */
int cli_option_error(const char *cmd, const so_error *err);

/* Options kept as KEY VALUE pairs until the model is loaded, then given to
 * the library's option setter of the command (so_sim_option, ...). */
typedef struct cli_keyvals {
    int n;
    const char *key[32], *value[32];
} cli_keyvals;
/* getopt_long val of the options that are library keys: their long name
 * is the key. */
#define CLI_KEY 0x10000
/* Append (o->name, value) for option o: a flag without argument is
 * "yes" (usage error when more than 32). */
int cli_keyval_option(const char *cmd, cli_keyvals *kv, const struct option *o, const char *value);

/* Options given twice: one that takes a value used to replace the first
 * value silently (--out a --out b wrote b).  A cli_seen remembers the
 * first value of every option; cli_once refuses a second one (usage error,
 * exit 2, naming both values) before anything is read or computed.  id is
 * anything unique to the option (its getopt code), name its long name
 * without "--".  Switches without a value may repeat (they mean the same
 * thing once); so may the options a command lets repeat (run --set). */
typedef struct cli_seen {
    int n;
    int id[128];
    const char *value[128];
} cli_seen;
int cli_once(const char *cmd, cli_seen *seen, int id, const char *name, const char *value);
/* cli_once for getopt_long's code c and its optarg: the option of opts
 * whose val is c; nothing for a switch, an unknown code or one in
 * repeatable (NULL: none). */
int cli_once_getopt(const char *cmd, cli_seen *seen, const struct option *opts,
                    const char *repeatable, int c, const char *arg);

/* Parse "NAME=VALUE,..." speeds (deg/s for rotations, m/s for
 * translations) into SI values; set[i] = 1 for every coordinate named. */
int cli_parse_speed_list(const char *cmd, const char *opt, const so_model *m, const char *list,
                         int *set, double *value);

/* Options shared by the commands that read a model and a swing:
 * --data (d), --model (m), --side (S), --map (M), --quiet (q). */
typedef struct cli_inputs {
    const char *data, *model;
    so_map_opts map;
} cli_inputs;
/* 1 if getopt code c is one of those (then *rc is 0 or a usage error), 0 if
 * not. */
int cli_input_option(const char *cmd, int c, const char *arg, cli_inputs *in, int *rc);

/* --format simm|opensim into w->format (usage error otherwise).  Without
 * --format the writer chooses by extension: .sto is OpenSim's format. */

extern int cli_quiet;  /* --quiet: no progress on stderr */

/* swingopt TASK for the tasks of the task layer (cli_task.c). */
#include "swingopt/task.h"
int cli_task_main(so_task task, int argc, char **argv);
/* Run a built and checked spec as swingopt TASK does: progress on stderr
 * (unless --quiet), the interrupt handler and cli_cancelled as the cancel
 * test, so_task_run, so_task_write, the report and the "wrote" lines on
 * stdout (unless --quiet).  Returns the exit status: 0, 1 not converged or
 * numerical failure, 2 bad input, 3 interrupted, 4 environment.  Used by swingopt TASK and
 * swingopt run. */
int cli_task_execute(const char *cmd, so_task_spec *t);


#endif
