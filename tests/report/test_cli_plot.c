/* `swingopt plot` end to end: hand-written SIMM files, exit codes, quiet
 * stderr, valid output, no output on bad input. */
#include "../tap.h"
#include "report_util.h"

#include <sys/wait.h>

static const char *exe;
static char dir[256];

/* Run "exe ARGS" with stdout/stderr to files; exit status or -1. */
static int run(const char *args, char *err_text, size_t errsz)
{
    char cmd[4096], errf[512], outf[512];
    snprintf(errf, sizeof errf, "%s/stderr.txt", dir);
    snprintf(outf, sizeof outf, "%s/stdout.txt", dir);
    snprintf(cmd, sizeof cmd, "'%s' plot %s >'%s' 2>'%s'", exe, args, outf, errf);
    int st = system(cmd);
    /* stderr (messages), then stdout (the wrote line) */
    if (err_text && errsz) {
        err_text[0] = '\0';
        char *t = slurp(errf, NULL), *o = slurp(outf, NULL);
        snprintf(err_text, errsz, "%s%s", t ? t : "", o ? o : "");
        free(t);
        free(o);
    }
    remove(errf);
    remove(outf);
    return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A SIMM motion file with or without torque columns (angles in deg). */
static void write_mot(const char *path, const char *name, int torques, double phase)
{
    FILE *fp = fopen(path, "w");
    const int nrow = 41;
    fprintf(fp, "name %s\ndatacolumns %d\ndatarows %d\nrange 0.000000 0.400000\nendheader\n",
            name, torques ? 7 : 4, nrow);
    fprintf(fp, "time\thip_angle\tknee_angle\tankle_angle%s\n",
            torques ? "\thip_angle_torque\tknee_angle_torque\tankle_angle_torque" : "");
    for (int r = 0; r < nrow; r++) {
        double t = 0.4 * r / (nrow - 1), w = 2 * M_PI * t / 0.4;
        fprintf(fp, "%.6f\t%.6f\t%.6f\t%.6f", t, -10 + 35 * sin(0.5 * w + phase),
                -60 * sin(0.5 * w) * sin(0.5 * w + phase), 5 * sin(w + phase));
        if (torques) fprintf(fp, "\t%.6f\t%.6f\t%.6f", 30 * cos(w), -12 * sin(w), 2 * sin(w));
        fprintf(fp, "\n");
    }
    fclose(fp);
}

int main(void)
{
    exe = getenv("SWINGOPT_EXE");
    if (!exe || !file_exists(exe)) {
        tap_skip("SWINGOPT_EXE not set: CLI tests skipped");
        return tap_done();
    }
    if (!scratch_dir(dir, sizeof dir, "cliplot")) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    char inv[512], fwd[512], out[512], args[2048], msg[4096];
    snprintf(inv, sizeof inv, "%s/inv_swing.mot", dir);
    snprintf(fwd, sizeof fwd, "%s/for_swing.mot", dir);
    write_mot(inv, "inv_swing", 1, 0.0);
    write_mot(fwd, "for_swing", 0, 0.2);

    int rc = run("--help", NULL, 0);
    tap_ok(rc == 0, "--help exits 0 (%d)", rc);

    /* auto -> torques for one file with torque columns */
    snprintf(out, sizeof out, "%s/res/inv_torques.png", dir);
    snprintf(args, sizeof args, "'%s' --out '%s' --width 900 --height 1000 --quiet", inv, out);
    rc = run(args, msg, sizeof msg);
    unsigned w = 0, h = 0;
    tap_ok(rc == 0, "torque plot exits 0 (%d) '%s'", rc, msg);
    tap_ok(msg[0] == '\0', "stderr empty with --quiet ('%s')", msg);
    int hdr = png_header(out, &w, &h);
    tap_ok(hdr && w == 900 && h == 1000, "PNG %ux%u (want 900x1000)", w, h);

    /* two files -> angle overlay, SVG */
    snprintf(out, sizeof out, "%s/angles.svg", dir);
    snprintf(args, sizeof args, "'%s' '%s' --out='%s' --title 'Inverse vs forward'", inv, fwd,
             out);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 0 && strstr(msg, "angles of 2 files"), "angle overlay exits 0 (%d) '%s'", rc, msg);
    char *svg = slurp(out, NULL);
    tap_ok(svg && !strncmp(svg, "<?xml", 5) && strstr(svg, "<svg"), "SVG output");
    free(svg);

    /* forcing torques on a file without them: exit 2, names the column */
    snprintf(out, sizeof out, "%s/bad.png", dir);
    snprintf(args, sizeof args, "'%s' --kind torques --out '%s'", fwd, out);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "for_swing.mot") && strstr(msg, "hip_angle_torque"),
           "missing torque columns: exit %d, '%s'", rc, msg);
    tap_ok(!file_exists(out) && count_temp_files(dir) == 0, "no output and no temp file");

    /* usage errors */
    rc = run(inv, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "--out"), "no --out: exit %d '%s'", rc, msg);
    snprintf(args, sizeof args, "'%s' --kind bars --out '%s'", inv, out);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "bars"), "bad --kind: exit %d", rc);
    snprintf(args, sizeof args, "'%s' --out '%s/x.gif'", inv, dir);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "extension"), "bad extension: exit %d '%s'", rc, msg);
    snprintf(args, sizeof args, "'%s' '%s' --labels one --out '%s'", inv, fwd, out);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "--labels"), "label count mismatch: exit %d '%s'", rc, msg);
    snprintf(args, sizeof args, "'%s/none.mot' --out '%s'", dir, out);
    rc = run(args, msg, sizeof msg);
    tap_ok(rc == 2 && strstr(msg, "none.mot"), "missing input file: exit %d '%s'", rc, msg);
    tap_ok(!file_exists(out), "still no bad.png");

    /* --coords with the short names */
    snprintf(out, sizeof out, "%s/hip.png", dir);
    snprintf(args, sizeof args, "'%s' --kind angles --coords hip --out '%s' --quiet", inv, out);
    rc = run(args, msg, sizeof msg);
    hdr = png_header(out, &w, &h);
    tap_ok(rc == 0 && hdr && w == 1000 && h == 700,
           "--coords hip: exit %d, %ux%u (want 1000x700 for one panel)", rc, w, h);

    char res[600];
    snprintf(res, sizeof res, "%s/res", dir);
    scratch_remove(res);
    scratch_remove(dir);
    return tap_done();
}
