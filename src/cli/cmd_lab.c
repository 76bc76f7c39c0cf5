/* swingopt lab: the whole of Simulation Lab 2 in one run, and its report. */
#include "cli.h"
#include "swingopt/lab.h"
#include "swingopt/task.h"

#include <dirent.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define CMD "lab"

static void help(void)
{
    printf(
        "usage: swingopt lab [--data FILE | --kinematics IK.mot --grf GRF.mot] [--side r|l]\n"
        "                    [--map Q=COL,...] [--model FILE.sd] [--out-dir DIR] [--threads N]\n"
        "                    [--quiet]\n\n"
        "Runs every step of the lab on one swing and writes, into DIR (default\n"
        "results/lab; with --data or --kinematics X: results/<stem of X>/lab), the model file, every motion file, every plot, one JSON summary\n"
        "per step and a report (report.md, and report.html with the plots embedded)\n"
        "that answers the lab's questions with this run's numbers:\n"
        "   1 data                gait_swing.mot/.dat (the swing used)\n"
        "   2 model               leg_model.sd\n"
        "   3 inverse             inv_swing.mot, inv_torques.png, pelvis_forces.png\n"
        "                         (pelvis forces checked against M (a_G - g))\n"
        "   4 forward, sampled    for_swing.mot (torques interpolated, the lab's main.c)\n"
        "   5 forward, consistent for_swing_consistent.mot (inverse dynamics every step)\n"
        "   6 prescribed          for_pres_swing.mot (pelvis, ankle prescribed; sampled\n"
        "                         hip/knee torques); for_angles.png, for_errors.png\n"
        "   7 passive             for_pass_swing.mot, pass_angles.png, stick_passive.png\n"
        "   8 passive, free ankle for_pass_swing_free_ankle.mot\n"
        "   9 passive, ligament   for_pass_swing_ligament.mot, pass_stretch_angles.png\n"
        "  10 track               track_swing.mot, track_torques.png (sampled\n"
        "                         feedforward, 10 Hz computed-torque feedback)\n"
        "  11 collocate           collocate_swing.mot, collocate.png (Hermite-Simpson,\n"
        "                         101 nodes, W = 1e6, as swingopt collocate)\n"
        "Each step uses the defaults of the matching command (see its --help).\n\n"
        "  --data FILE        swing with q, u, udot (.mot/.sto/.dat); default: the\n"
        "                     built-in synthetic swing\n"
        "  --kinematics FILE  an inverse-kinematics trial (positions only) ...\n"
        "  --grf FILE         ... and its ground reactions: prepared as by swingopt\n"
        "                     prepare (6 Hz zero-lag Butterworth, first complete swing,\n"
        "                     20 N threshold)\n"
        "  --cutoff, --smoother, --threshold, --swing, --rows, --pad, --min-phase,\n"
        "  --grf-column, --events\n"
        "                     with --kinematics: any option of swingopt prepare (see\n"
        "                     its --help), given to the preparation; the report's data\n"
        "                     step records them (6 Hz is Winter's value for walking;\n"
        "                     for running the README argues for --cutoff 12, measured\n"
        "                     on a Hamner and Delp 2013 trial)\n"
        "  --side r|l         OpenSim column side (default r)\n"
        "  --map Q=COL,...    column overrides\n"
        "  --model FILE.sd    model (default: built-in problems/leg_model.sd)\n"
        "  --out-dir DIR      output directory (default results/lab, or results/<stem of\n"
        "                     the data>/lab; created if missing)\n"
        "  --threads N        threads of the passive searches (default 2; the range of\n"
        "                     swingopt passive --threads)\n"
        "  --quiet            no progress on stderr (one line per step otherwise) and no\n"
        "                     'wrote FILE' lines on stdout\n\n"
        "exit status: 0 every step ok; 1 a step failed or an optimiser did not converge\n"
        "(the report says which; the other steps still run); 2 bad input or usage;\n"
        SO_EENV_HELP);
}

/* "wrote DIR/NAME" on stdout for every file of dir changed since t0 (the
 * lab writes one folder; the report lists what each file is). */
static void print_written(const char *dir, const struct timespec *t0)
{
    struct dirent **names;
    int n = scandir(dir, &names, NULL, alphasort);
    for (int i = 0; i < n; i++) {
        char path[4096];
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]->d_name);
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode) &&
            (st.st_mtim.tv_sec > t0->tv_sec ||
             (st.st_mtim.tv_sec == t0->tv_sec && st.st_mtim.tv_nsec >= t0->tv_nsec)))
            printf("wrote %s\n", path);
        free(names[i]);
    }
    if (n >= 0) free(names);
}

static void progress_line(const char *line, void *user)
{
    (void)user;
    fprintf(stderr, "swingopt lab: %s\n", line);
}

int cmd_lab(int argc, char **argv)
{
    static const struct option opts[] = {
        {"data", required_argument, 0, 'd'},       {"kinematics", required_argument, 0, 'k'},
        {"grf", required_argument, 0, 'g'},        {"side", required_argument, 0, 'S'},
        {"map", required_argument, 0, 'M'},        {"model", required_argument, 0, 'm'},
        {"out-dir", required_argument, 0, 'o'},    {"threads", required_argument, 0, 't'},
        {"quiet", no_argument, 0, 'q'},            {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    so_lab_opts o;
    so_lab_defaults(&o);
    int c, rc, out_dir_given = 0;
    /* prepare's options (issue 14 item 3): any key of the prepare task's
     * table but its files, taken out of argv and given to that task */
    int kept = 1;
    cli_seen seen = {0}; /* an option given twice is refused */
    const so_task_option *prep_table;
    (void)so_task_options(SO_TASK_PREPARE, &prep_table);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        char key[64];
        const char *eq = a[0] == '-' && a[1] == '-' ? strchr(a, '=') : NULL;
        size_t len = eq ? (size_t)(eq - a - 2) : strlen(a) - (a[0] == '-' && a[1] == '-' ? 2 : 0);
        const so_task_option *po = NULL;
        if (a[0] == '-' && a[1] == '-' && len < sizeof key) {
            memcpy(key, a + 2, len);
            key[len] = '\0';
            if (strcmp(key, "kinematics") && strcmp(key, "grf") && strcmp(key, "out") &&
                strcmp(key, "summary"))
                po = so_task_option_find(SO_TASK_PREPARE, key);
        }
        if (!po || !po->arg) { argv[kept++] = argv[i]; continue; }
        const char *v = eq ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
        if (!v) return cli_usage(CMD, "--%s needs a value (%s)", key, po->arg);
        if (cli_once(CMD, &seen, 256 + (int)(po - prep_table), po->key, v)) return SO_EINPUT;
        if (o.nprepare == SO_LAB_MAX_PREPARE) return cli_usage(CMD, "too many prepare options");
        o.prepare_key[o.nprepare] = po->key;
        o.prepare_value[o.nprepare++] = v;
    }
    argc = kept;
    if (o.nprepare && !o.kinematics) {
        int has_k = 0;
        for (int i = 1; i < argc; i++)
            if (!strncmp(argv[i], "--kinematics", 12)) has_k = 1;
        if (!has_k)
            return cli_usage(CMD, "--%s is an option of the trial's preparation: give "
                             "--kinematics and --grf", o.prepare_key[0]);
    }
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (cli_once_getopt(CMD, &seen, opts, NULL, c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'd': o.data = optarg; break;
        case 'k': o.kinematics = optarg; break;
        case 'g': o.grf = optarg; break;
        case 'S':
            if (strcmp(optarg, "r") && strcmp(optarg, "l"))
                return cli_usage(CMD, "--side must be r or l, not '%s'", optarg);
            o.map.side = optarg[0];
            break;
        case 'M': o.map.map = optarg; break;
        case 'm': o.model = optarg; break;
        case 'o': o.out_dir = optarg; out_dir_given = 1; break;
        case 't':
            o.threads = optarg; /* checked by the passive task's setter (so_lab_run) */
            break;
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage(CMD, "unexpected argument '%s'", argv[optind]);
    if (o.data && (o.kinematics || o.grf))
        return cli_usage(CMD, "give either --data or --kinematics with --grf, not both");
    if (!o.kinematics != !o.grf) return cli_usage(CMD, "--kinematics and --grf go together");
    if (!o.out_dir[0]) return cli_usage(CMD, "--out-dir must not be empty");
    if (!cli_quiet) o.progress = progress_line;
    /* a run on other data than the built-in swing: results/<stem>/lab */
    char dir[1100];
    const char *data = o.data ? o.data : o.kinematics;
    if (data && !out_dir_given) {
        char stem[1024];
        so_path_stem(data, stem, sizeof stem);
        if (stem[0] && strcmp(stem, ".") && strcmp(stem, "..")) {
            snprintf(dir, sizeof dir, "results/%s/lab", stem);
            o.out_dir = dir;
        }
    }

    so_lab_result res;
    so_error err = {0};
    /* the file system's clock, coarse: a file written now has at least
     * this mtime */
    struct timespec t0;
    clock_gettime(CLOCK_REALTIME_COARSE, &t0);
    rc = so_lab_run(&o, &res, &err);
    if (res.report_written && !cli_quiet)
        fprintf(stderr, "swingopt lab: %s, %s (%.2f s)\n", res.report_md, res.report_html, res.wall_seconds);
    if (!cli_quiet) print_written(o.out_dir, &t0);
    if (rc) return cli_fail(CMD, &err);
    return 0;
}
