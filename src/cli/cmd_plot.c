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
        "                    toe) at N evenly spaced instants, equal scales, ground\n"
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
        "column; no plot is written then)\n");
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
        fprintf(stderr, "swingopt plot: wrote %s (stick figure of %d file%s, %d poses every %.3f s, "
                        "%.0f px per m)\n", out, nfiles, nfiles == 1 ? "" : "s", info.frames, info.dt,
                info.px_per_m_x);
    for (int i = 0; i < 2; i++) {
        so_traj_delete(sw[i]);
        so_motion_free(mo[i]);
    }
    so_model_free(m);
    return rc ? cli_fail(cmd, &err) : 0;
}

int cmd_plot(int argc, char **argv)
{
    const char *cmd = "plot";
    const char *files[MAX_FILES];
    int nfiles = 0;
    const char *out = NULL, *kind_s = "auto", *title = NULL, *labels_s = NULL,
               *coords_s = NULL;
    int width = 0, height = 0, stick = 0, frames = 0;
    double font_scale = 0, belt = -1;
    const char *model_path = NULL;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(); return 0; }
        if (!strcmp(a, "--quiet")) { cli_quiet = 1; continue; }
        if (!strcmp(a, "--stick")) { stick = 1; continue; }
        if (a[0] == '-' && a[1] == '-') {
            /* --opt VALUE or --opt=VALUE */
            char name[64];
            const char *eq = strchr(a, '=');
            const char *val = NULL;
            size_t len = eq ? (size_t)(eq - a) : strlen(a);
            if (len >= sizeof name) return cli_usage(cmd, "unknown option '%s'", a);
            memcpy(name, a, len);
            name[len] = '\0';
            if (eq) val = eq + 1;
            else if (i + 1 < argc) val = argv[++i];
            else return cli_usage(cmd, "%s needs a value", name);
            if (!strcmp(name, "--out")) out = val;
            else if (!strcmp(name, "--kind")) kind_s = val;
            else if (!strcmp(name, "--title")) title = val;
            else if (!strcmp(name, "--labels")) labels_s = val;
            else if (!strcmp(name, "--coords")) coords_s = val;
            else if (!strcmp(name, "--model")) model_path = val;
            else if (!strcmp(name, "--belt-speed")) {
                if (cli_parse_double(cmd, name, val, &belt)) return SO_EINPUT;
                if (!(belt >= 0 && belt <= 20))
                    return cli_usage(cmd, "--belt-speed %g out of range (0..20 m/s)", belt);
            }
            else if (!strcmp(name, "--frames")) {
                if (cli_parse_int(cmd, name, val, &frames)) return SO_EINPUT;
                if (frames < 2 || frames > 200)
                    return cli_usage(cmd, "--frames %d out of range (2..200)", frames);
            }
            else if (!strcmp(name, "--width")) {
                if (cli_parse_int(cmd, name, val, &width)) return SO_EINPUT;
                if (width < 100 || width > 20000)
                    return cli_usage(cmd, "--width %d out of range (100..20000)", width);
            } else if (!strcmp(name, "--height")) {
                if (cli_parse_int(cmd, name, val, &height)) return SO_EINPUT;
                if (height < 100 || height > 20000)
                    return cli_usage(cmd, "--height %d out of range (100..20000)", height);
            } else if (!strcmp(name, "--font-scale")) {
                if (cli_parse_double(cmd, name, val, &font_scale)) return SO_EINPUT;
                if (!(font_scale >= 0.2 && font_scale <= 5))
                    return cli_usage(cmd, "--font-scale %g out of range (0.2..5)", font_scale);
            } else
                return cli_usage(cmd, "unknown option '%s'", name);
            continue;
        }
        if (nfiles == MAX_FILES) return cli_usage(cmd, "at most %d files", MAX_FILES);
        files[nfiles++] = a;
    }
    if (nfiles == 0) return cli_usage(cmd, "no motion file given");
    if (!out) return cli_usage(cmd, "--out FILE is required");
    if (stick) return plot_stick(files, nfiles, out, title, labels_s, model_path, width, frames, belt);
    if (model_path || frames || belt >= 0)
        return cli_usage(cmd, "--model, --frames and --belt-speed go with --stick");

    so_plot_kind kind;
    if (!strcmp(kind_s, "auto")) kind = SO_PLOT_AUTO;
    else if (!strcmp(kind_s, "torques")) kind = SO_PLOT_TORQUES;
    else if (!strcmp(kind_s, "angles")) kind = SO_PLOT_ANGLES;
    else return cli_usage(cmd, "--kind '%s': use auto, torques or angles", kind_s);
    if (!so_plot_device_for(out))
        return cli_usage(cmd, "--out %s: cannot tell the format from the extension "
                              "(use .png, .svg or .pdf)", out);

    char labels_buf[2048], coords_buf[1024];
    char *labels[MAX_FILES];
    char *coords[MAX_COORDS];
    char coord_names[MAX_COORDS][80];
    const char *coord_ptr[MAX_COORDS];
    int ncoords = 0;
    char stems[MAX_FILES][256];
    const char *label_ptr[MAX_FILES];
    for (int i = 0; i < nfiles; i++) {
        so_path_stem(files[i], stems[i], sizeof stems[i]);
        label_ptr[i] = stems[i];
    }
    if (labels_s) {
        if (strlen(labels_s) >= sizeof labels_buf) return cli_usage(cmd, "--labels too long");
        strcpy(labels_buf, labels_s);
        int nl = split_list(labels_buf, labels, MAX_FILES);
        if (nl != nfiles)
            return cli_usage(cmd, "--labels has %d names for %d files", nl < 0 ? MAX_FILES + 1 : nl,
                             nfiles);
        for (int i = 0; i < nfiles; i++) label_ptr[i] = labels[i];
    }
    if (coords_s) {
        if (strlen(coords_s) >= sizeof coords_buf) return cli_usage(cmd, "--coords too long");
        strcpy(coords_buf, coords_s);
        ncoords = split_list(coords_buf, coords, MAX_COORDS);
        if (ncoords < 1)
            return cli_usage(cmd, "--coords: give 1 to %d coordinate names", MAX_COORDS);
        for (int k = 0; k < ncoords; k++) {
            const char *c = coords[k];
            /* the short joint names */
            if (!strcmp(c, "hip") || !strcmp(c, "knee") || !strcmp(c, "ankle"))
                snprintf(coord_names[k], sizeof coord_names[k], "%s_angle", c);
            else
                snprintf(coord_names[k], sizeof coord_names[k], "%s", c);
            coord_ptr[k] = coord_names[k];
        }
    }

    so_motion *mo[MAX_FILES] = {0};
    so_error err = {0};
    int rc = SO_OK;
    for (int i = 0; i < nfiles && !rc; i++) {
        so_motion_read_opts ro;
        memset(&ro, 0, sizeof ro);
        rc = so_motion_read(files[i], &ro, &mo[i], &err);
    }
    if (!rc) {
        so_plot_opts po;
        memset(&po, 0, sizeof po);
        po.width = width;
        po.height = height;
        po.title = title;
        po.font_scale = font_scale;
        if (ncoords) { po.coords = coord_ptr; po.ncoords = ncoords; }
        const so_motion *const *tables = (const so_motion *const *)mo;
        so_plot_kind used = kind == SO_PLOT_AUTO ? so_plot_kind_for(tables, nfiles, &po) : kind;
        rc = so_plot_motions(out, used, tables, label_ptr, nfiles, &po, &err);
        if (!rc && !cli_quiet)
            fprintf(stderr, "swingopt plot: wrote %s (%s of %d file%s)\n", out,
                    used == SO_PLOT_TORQUES ? "torques" : "angles", nfiles,
                    nfiles == 1 ? "" : "s");
    }
    for (int i = 0; i < nfiles; i++) so_motion_free(mo[i]);
    return rc ? cli_fail(cmd, &err) : 0;
}
