/* swingopt plot: joint torques or joint angles from motion files. */
#include "cli.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"
#include "swingopt/stick.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FILES 16
#define MAX_COORDS 12

static void help(void)
{
    printf(
        "usage: swingopt plot FILE [FILE...] --out PLOT.png|.svg|.pdf [options]\n"
        "       swingopt plot --stick FILE.mot [FILE2.mot] --out PLOT.png [--model FILE.sd]\n"
        "                 [--frames N]\n"
        "\n"
        "Plot motion tables (SIMM .mot, OpenSim .mot/.sto, headerless .dat) against\n"
        "time, one panel per coordinate, hip/knee/ankle by default.\n"
        "  torques: the <q>_torque columns of one inverse-dynamics table (N m),\n"
        "           e.g. results/inv_swing.mot;\n"
        "  angles:  the <q> columns of one or more tables overlaid (deg); the first\n"
        "           file is the data (thick black line), e.g.\n"
        "           swingopt plot inv_swing.mot for_swing.mot --out results/angles.png\n"
        "The legend names each table by its file name without directory and\n"
        "extension.  The output format follows the extension of --out; the file is\n"
        "written under a temporary name and renamed into place.\n"
        "\n"
        "options:\n"
        "  --out FILE        output plot (required); .png, .svg or .pdf\n"
        "  --kind K          auto|torques|angles (default auto: torques when there is\n"
        "                    one file and it has *_torque columns, else angles)\n"
        "  --title T         figure title (default: \"Joint torques: NAME\" or\n"
        "                    \"Joint angles\"; --title '' for none)\n"
        "  --labels A,B,...  legend labels, one per file (default: file stems)\n"
        "  --coords Q,Q,...  coordinates to plot (default hip_angle,knee_angle,\n"
        "                    ankle_angle; hip, knee, ankle are accepted too)\n"
        "  --width PX        width in pixels (default 1000)\n"
        "  --height PX       height in pixels (default 300 + 300 per panel)\n"
        "  --font-scale X    character size factor (default 1)\n"
        "  --quiet           do not report the written file on stderr\n"

        "  --help            this text\n"
        "stick figure (--stick):\n"
        "  --stick           stroboscopic side view of the leg instead of curves:\n"
        "                    pelvis origin-hip, thigh, shank and foot (ankle, heel,\n"
        "                    ball, toes bent up at the ball where they meet the\n"
        "                    ground) at N evenly spaced instants, equal scales, ground\n"
        "                    line y = 0; FILE in black, FILE2 (same instants) in\n"
        "                    vermillion, e.g. swingopt plot --stick gait_swing.mot\n"
        "                    for_pass_swing.mot --out stick.png.  Files need the q\n"
        "                    columns (SIMM or OpenSim names, as for --data)\n"
        "  --model FILE.sd   model for the segment geometry (default: built-in leg)\n"
        "  --frames N        poses drawn (default 11)\n"
        "  --belt-speed V    shift every point forward by V (t - t0), m/s, as if a\n"
        "                    treadmill trial were walked over ground (default: 1.3\n"
        "                    when the pelvis moves less than 0.3 m forward, else 0;\n"
        "                    0: never)\n"
        "  --width PX        as above (default 1200; the height follows the motion)\n"        "\n"
        "exit status: 0 written, 2 bad input or usage (e.g. a file lacks a needed\n"
        "column; no plot is written then);\n"
        SO_EENV_HELP);
}

/* Split a comma list into at most max items (in place in buf). */
static int split_list(char *buf, char **items, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == max) return -1;
        items[n++] = tok;
    }
    return n;
}

/* --stick: one or two motion files as a stroboscopic stick figure. */
static int plot_stick(const char *const *files, int nfiles, const char *out, const char *title,
                      const char *labels_s, const char *model_path, int width, int frames,
                      double belt)
{
    const char *cmd = "plot";
    if (nfiles > 2) return cli_usage(cmd, "--stick takes 1 or 2 motion files, not %d", nfiles);
    if (!so_plot_device_for(out))
        return cli_usage(cmd, "--out %s: cannot tell the format from the extension "
                              "(use .png, .svg or .pdf)", out);
    char stems[2][256], labels_buf[1024];
    const char *label_ptr[2];
    for (int i = 0; i < nfiles; i++) {
        so_path_stem(files[i], stems[i], sizeof stems[i]);
        label_ptr[i] = stems[i];
    }
    if (labels_s) {
        char *items[3];
        if (strlen(labels_s) >= sizeof labels_buf) return cli_usage(cmd, "--labels too long");
        strcpy(labels_buf, labels_s);
        int nl = split_list(labels_buf, items, 2);
        if (nl != nfiles)
            return cli_usage(cmd, "--labels has %s names for %d files", nl < 0 ? "too many" : "other", nfiles);
        for (int i = 0; i < nfiles; i++) label_ptr[i] = items[i];
    }
    so_model *m = NULL;
    cli_interrupt_arm(1); /* nothing is written before cli_interrupt_checkpoint */
    int rc = cli_load_model(cmd, model_path, 0, &m);
    if (rc) return rc;
    so_error err = {0};
    so_motion *mo[2] = {0};
    so_traj *sw[2] = {0};
    so_map_opts map = {0};
    map.differentiate = 1;  /* only the positions are drawn */
    for (int i = 0; i < nfiles && !rc; i++) {
        rc = so_motion_read(files[i], NULL, &mo[i], &err);
        if (!rc) rc = so_swing_from_motion(m, mo[i], &map, &sw[i], &err);
    }
    so_stick_info info;
    if (!rc) rc = cli_interrupt_checkpoint(&err);
    if (!rc) {
        so_stick_opts so;
        so_stick_defaults(&so);
        if (width) so.width = width;
        if (frames) so.frames = frames;
        so.belt_speed = belt;
        so.title = title;
        rc = so_plot_stick(out, m, (const so_traj *const *)sw, label_ptr, nfiles, &so, &info, &err);
    }
    if (!rc && !cli_quiet)
        printf("wrote %s (stick figure of %d file%s, %d poses every %.3f s, %.0f px per m)\n", out, nfiles, nfiles == 1 ? "" : "s", info.frames, info.dt,
                info.px_per_m_x);
    for (int i = 0; i < 2; i++) {
        so_traj_delete(sw[i]);
        so_motion_free(mo[i]);
    }
    so_model_free(m);
    return rc ? cli_fail(cmd, &err) : 0;
}

/* The command line of swingopt plot. */
typedef struct plot_args {
    const char *files[MAX_FILES];
    int nfiles;
    const char *out, *kind_s, *title, *labels_s, *coords_s, *model_path;
    int width, height, stick, frames;
    double font_scale, belt;
    cli_seen seen; /* an option given twice is refused */
} plot_args;

/* an integer option and its range */
static int int_in_range(const char *cmd, const char *name, const char *val, int lo, int hi, int *x)
{
    if (cli_parse_int(cmd, name, val, x)) return SO_EINPUT;
    if (*x < lo || *x > hi) return cli_usage(cmd, "%s %d out of range (%d..%d)", name, *x, lo, hi);
    return SO_OK;
}

/* one --opt VALUE (or --opt=VALUE) at argv[*i]; *i moves past the value */
static int parse_option(const char *cmd, int argc, char **argv, int *i, plot_args *A)
{
    const char *a = argv[*i];
    char name[64];
    const char *eq = strchr(a, '=');
    const char *val = NULL;
    size_t len = eq ? (size_t)(eq - a) : strlen(a);
    if (len >= sizeof name) return cli_usage(cmd, "unknown option '%s'", a);
    memcpy(name, a, len);
    name[len] = '\0';
    if (eq) val = eq + 1;
    else if (*i + 1 < argc) val = argv[++*i];
    else return cli_usage(cmd, "%s needs a value", name);
    static const char *const names[] = {"--out", "--kind", "--title", "--labels", "--coords", "--model",
                                        "--belt-speed", "--frames", "--width", "--height", "--font-scale"};
    for (int k = 0; k < (int)(sizeof names / sizeof names[0]); k++)
        if (!strcmp(name, names[k]) && cli_once(cmd, &A->seen, k, name + 2, val)) return SO_EINPUT;
    if (!strcmp(name, "--out")) A->out = val;
    else if (!strcmp(name, "--kind")) A->kind_s = val;
    else if (!strcmp(name, "--title")) A->title = val;
    else if (!strcmp(name, "--labels")) A->labels_s = val;
    else if (!strcmp(name, "--coords")) A->coords_s = val;
    else if (!strcmp(name, "--model")) A->model_path = val;
    else if (!strcmp(name, "--belt-speed")) {
        if (cli_parse_double(cmd, name, val, &A->belt)) return SO_EINPUT;
        if (!(A->belt >= 0 && A->belt <= 20))
            return cli_usage(cmd, "--belt-speed %g out of range (0..20 m/s)", A->belt);
    }
    else if (!strcmp(name, "--frames")) return int_in_range(cmd, name, val, 2, 200, &A->frames);
    else if (!strcmp(name, "--width")) return int_in_range(cmd, name, val, 100, 20000, &A->width);
    else if (!strcmp(name, "--height")) return int_in_range(cmd, name, val, 100, 20000, &A->height);
    else if (!strcmp(name, "--font-scale")) {
        if (cli_parse_double(cmd, name, val, &A->font_scale)) return SO_EINPUT;
        if (!(A->font_scale >= 0.2 && A->font_scale <= 5))
            return cli_usage(cmd, "--font-scale %g out of range (0.2..5)", A->font_scale);
    } else
        return cli_usage(cmd, "unknown option '%s'", name);
    return SO_OK;
}

/* The arguments; -1 when --help was shown. */
static int parse_args(const char *cmd, int argc, char **argv, plot_args *A)
{
    memset(A, 0, sizeof *A);
    A->kind_s = "auto";
    A->belt = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(); return -1; }
        if (!strcmp(a, "--quiet")) { cli_quiet = 1; continue; }
        if (!strcmp(a, "--stick")) { A->stick = 1; continue; }
        if (a[0] == '-' && a[1] == '-') {
            int rc = parse_option(cmd, argc, argv, &i, A);
            if (rc) return rc;
            continue;
        }
        if (A->nfiles == MAX_FILES) return cli_usage(cmd, "at most %d files", MAX_FILES);
        A->files[A->nfiles++] = a;
    }
    if (A->nfiles == 0) return cli_usage(cmd, "no motion file given");
    if (!A->out) return cli_usage(cmd, "--out FILE is required");
    return SO_OK;
}

/* The legend labels (--labels, else the file stems) and the coordinates
 * plotted (--coords, the short joint names expanded). */
typedef struct plot_names {
    char labels_buf[2048], coords_buf[1024];
    char *labels[MAX_FILES];
    char *coords[MAX_COORDS];
    char coord_names[MAX_COORDS][80];
    const char *coord_ptr[MAX_COORDS];
    int ncoords;
    char stems[MAX_FILES][256];
    const char *label_ptr[MAX_FILES];
} plot_names;

static int plot_names_of(const char *cmd, const plot_args *A, plot_names *N)
{
    N->ncoords = 0;
    for (int i = 0; i < A->nfiles; i++) {
        so_path_stem(A->files[i], N->stems[i], sizeof N->stems[i]);
        N->label_ptr[i] = N->stems[i];
    }
    if (A->labels_s) {
        if (strlen(A->labels_s) >= sizeof N->labels_buf) return cli_usage(cmd, "--labels too long");
        strcpy(N->labels_buf, A->labels_s);
        int nl = split_list(N->labels_buf, N->labels, MAX_FILES);
        if (nl != A->nfiles)
            return cli_usage(cmd, "--labels has %d names for %d files", nl < 0 ? MAX_FILES + 1 : nl,
                             A->nfiles);
        for (int i = 0; i < A->nfiles; i++) N->label_ptr[i] = N->labels[i];
    }
    if (A->coords_s) {
        if (strlen(A->coords_s) >= sizeof N->coords_buf) return cli_usage(cmd, "--coords too long");
        strcpy(N->coords_buf, A->coords_s);
        N->ncoords = split_list(N->coords_buf, N->coords, MAX_COORDS);
        if (N->ncoords < 1)
            return cli_usage(cmd, "--coords: give 1 to %d coordinate names", MAX_COORDS);
        for (int k = 0; k < N->ncoords; k++) {
            const char *c = N->coords[k];
            /* the short joint names */
            if (!strcmp(c, "hip") || !strcmp(c, "knee") || !strcmp(c, "ankle"))
                snprintf(N->coord_names[k], sizeof N->coord_names[k], "%s_angle", c);
            else
                snprintf(N->coord_names[k], sizeof N->coord_names[k], "%s", c);
            N->coord_ptr[k] = N->coord_names[k];
        }
    }
    return SO_OK;
}

/* reads the motion files and draws them */
static int plot_files(const plot_args *A, so_plot_kind kind, const plot_names *N, so_error *err)
{
    so_motion *mo[MAX_FILES] = {0};
    const int nfiles = A->nfiles;
    int rc = SO_OK;
    cli_interrupt_arm(1); /* nothing is written before cli_interrupt_checkpoint */
    for (int i = 0; i < nfiles && !rc; i++) {
        so_motion_read_opts ro;
        memset(&ro, 0, sizeof ro);
        rc = so_motion_read(A->files[i], &ro, &mo[i], err);
    }
    if (!rc) rc = cli_interrupt_checkpoint(err);
    if (!rc) {
        so_plot_opts po;
        memset(&po, 0, sizeof po);
        po.width = A->width;
        po.height = A->height;
        po.title = A->title;
        po.font_scale = A->font_scale;
        if (N->ncoords) { po.coords = N->coord_ptr; po.ncoords = N->ncoords; }
        const so_motion *const *tables = (const so_motion *const *)mo;
        so_plot_kind used = kind == SO_PLOT_AUTO ? so_plot_kind_for(tables, nfiles, &po) : kind;
        rc = so_plot_motions(A->out, used, tables, N->label_ptr, nfiles, &po, err);
        if (!rc && !cli_quiet)
            printf("wrote %s (%s of %d file%s)\n", A->out,
                    used == SO_PLOT_TORQUES ? "torques" : "angles", nfiles,
                    nfiles == 1 ? "" : "s");
    }
    for (int i = 0; i < nfiles; i++) so_motion_free(mo[i]);
    return rc;
}

/* Stages: the arguments, the stick figure or else the kind, the names and
 * the plot of the files. */
int cmd_plot(int argc, char **argv)
{
    const char *cmd = "plot";
    plot_args A;
    int rc = parse_args(cmd, argc, argv, &A);
    if (rc) return rc < 0 ? 0 : rc;
    so_error perr = {0};
    so_outplan *plan = cli_plan_begin();
    for (int i = 0; i < A.nfiles; i++) rc = cli_plan_io(plan, rc, 0, A.files[i], "the input", &perr);
    rc = cli_plan_io(plan, rc, 0, A.model_path, "--model", &perr);
    rc = cli_plan_io(plan, rc, 1, A.out, "--out", &perr);
    if ((rc = cli_plan_check(cmd, &plan, rc, &perr))) return rc;
    so_outplan_free(plan);
    if (A.stick)
        return plot_stick(A.files, A.nfiles, A.out, A.title, A.labels_s, A.model_path, A.width,
                          A.frames, A.belt);
    if (A.model_path || A.frames || A.belt >= 0)
        return cli_usage(cmd, "--model, --frames and --belt-speed go with --stick");

    so_plot_kind kind;
    if (!strcmp(A.kind_s, "auto")) kind = SO_PLOT_AUTO;
    else if (!strcmp(A.kind_s, "torques")) kind = SO_PLOT_TORQUES;
    else if (!strcmp(A.kind_s, "angles")) kind = SO_PLOT_ANGLES;
    else return cli_usage(cmd, "--kind '%s': use auto, torques or angles", A.kind_s);
    if (!so_plot_device_for(A.out))
        return cli_usage(cmd, "--out %s: cannot tell the format from the extension "
                              "(use .png, .svg or .pdf)", A.out);
    plot_names N;
    if ((rc = plot_names_of(cmd, &A, &N))) return rc;
    so_error err = {0};
    rc = plot_files(&A, kind, &N, &err);
    return rc ? cli_fail(cmd, &err) : 0;
}
