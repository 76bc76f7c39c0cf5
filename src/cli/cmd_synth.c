/* swingopt synth: regenerate the built-in synthetic reference swing
 * (data/gait_swing.mot and data/gait_swing.dat) from the landmark table in
 * src/motion/synth.c. */
#include "cli.h"
#include "swingopt/synth.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *synth_help =
    "usage: swingopt synth [--rows N] [--out FILE.mot] [--dat FILE.dat | --no-dat]\n"
    "                      [--model FILE.sd] [--quiet]\n"
    "\n"
    "Build the synthetic reference swing from published normal-gait landmarks\n"
    "(joint angles and pelvis motion over the gait cycle at natural cadence; see\n"
    "src/motion/synth.c for the table and its sources), fit each coordinate over\n"
    "the whole cycle with a smooth periodic curve (a truncated Fourier series of\n"
    "the stride frequency, 8 harmonics for the joints, least squares with a small\n"
    "curvature penalty; landmarks within 2 deg), and write the swing phase\n"
    "(toe-off to heel strike) with analytic speeds and accelerations.  The result\n"
    "is what the library embeds as its default swing.\n"
    "\n"
    "options:\n"
    "  --rows N        samples from toe-off to heel strike, N >= 4 (default 101)\n"
    "  --out FILE      SIMM motion file: time, q, q_vel, q_acc; angles in degrees\n"
    "                  (default data/gait_swing.mot, relative to the current\n"
    "                  directory: run from the source root to regenerate)\n"
    "  --dat FILE      the same rows without header (default: FILE of --out with\n"
    "                  .mot replaced by .dat)\n"
    "  --no-dat        do not write the .dat file\n"
    "  --model FILE    order and names of the coordinates (default: built-in\n"
    "                  model); it must have exactly the table's coordinates\n"
    "  --quiet         no summary on stderr\n"
    "  --help          this text\n"
    "\n"
    "exit status: 0 success, 1 numerical failure, 2 bad input or usage,\n"
    SO_EENV_HELP;

int cmd_synth(int argc, char **argv)
{
    const char *cmd = "synth";
    int rows = 101;
    const char *out = "data/gait_swing.mot";
    const char *dat = NULL;
    const char *model_path = NULL;
    int no_dat = 0;
    cli_seen seen = {0}; /* an option given twice is refused */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(synth_help, stdout);
            return SO_OK;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            cli_quiet = 1;
        } else if (!strcmp(a, "--no-dat")) {
            no_dat = 1;
        } else if (!strcmp(a, "--rows") || !strcmp(a, "--out") || !strcmp(a, "--dat")
                   || !strcmp(a, "--model")) {
            if (i + 1 >= argc) return cli_usage(cmd, "%s needs a value", a);
            const char *v = argv[++i];
            if (cli_once(cmd, &seen, a[2], a + 2, v)) return SO_EINPUT; /* r, o, d, m */
            if (!strcmp(a, "--rows")) {
                int rc = cli_parse_int(cmd, a, v, &rows);
                if (rc) return rc;
                if (rows < 4 || rows > 1000000)
                    return cli_usage(cmd, "--rows: %d is out of range 4..1000000 (a motion "
                                     "file needs 4 rows)", rows);
            } else if (!strcmp(a, "--out")) {
                out = v;
            } else if (!strcmp(a, "--dat")) {
                dat = v;
            } else {
                model_path = v;
            }
        } else {
            return cli_usage(cmd, "unknown option '%s'", a);
        }
    }
    if (!out[0]) return cli_usage(cmd, "--out: empty file name");
    if (dat && no_dat) return cli_usage(cmd, "--dat and --no-dat exclude each other");

    char dat_buf[4096];
    if (!dat && !no_dat) {
        size_t n = strlen(out);
        if (n + 5 > sizeof dat_buf) return cli_usage(cmd, "--out: path too long");
        memcpy(dat_buf, out, n + 1);
        char *dot = strrchr(dat_buf, '.');
        char *slash = strrchr(dat_buf, '/');
        if (dot && (!slash || dot > slash + 1) && !strcmp(dot, ".mot")) *dot = '\0';
        strcat(dat_buf, ".dat");
        dat = dat_buf;
    }
    if (dat && !strcmp(dat, out))
        return cli_usage(cmd, "--dat: same file as --out (%s)", out);

    so_error err = {0};
    so_outplan *plan = cli_plan_begin();
    int rc = cli_plan_io(plan, 0, 0, model_path, "--model", &err);
    rc = cli_plan_io(plan, rc, 1, out, "--out", &err);
    rc = cli_plan_io(plan, rc, 1, dat, "--dat", &err);
    if ((rc = cli_plan_check(cmd, &plan, rc, &err))) return rc;
    so_model *m = NULL;
    cli_interrupt_arm(1); /* nothing is written before cli_interrupt_checkpoint */
    rc = cli_load_model(cmd, model_path, 0, &m);
    if (rc) {
        so_outplan_free(plan);
        return rc;
    }

    const so_synth_spec *spec = so_synth_default_spec();
    so_traj *s = NULL;
    rc = so_synth_swing(spec, m, rows, &s, &err);
    if (!rc) rc = cli_interrupt_checkpoint(&err);
    const char *tout = NULL, *tdat = NULL;
    if (!rc && (!(tout = cli_plan_stage(plan, out, &err)) || (dat && !(tdat = cli_plan_stage(plan, dat, &err)))))
        rc = err.code;
    if (!rc) rc = so_synth_write(spec, m, s, tout, tdat, &err);
    if (rc) so_outplan_explain(plan, &err);
    if (!rc) rc = so_outplan_commit(plan, &err);
    so_outplan_free(plan);
    if (rc) {
        so_traj_delete(s);
        so_model_free(m);
        return cli_fail(cmd, &err);
    }
    if (!cli_quiet) {
        printf("wrote %s: %d rows, swing %.4f s (toe-off at %.0f %% of a %.3f s stride)\n", out, rows,
               s->t[s->n - 1], spec->toe_off, spec->stride_time);
        if (dat) printf("wrote %s\n", dat);
    }
    so_traj_delete(s);
    so_model_free(m);
    return SO_OK;
}
