/* swingopt inverse: joint torques and pelvis forces of a measured swing. */
#include "cli.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"
#include "swingopt/simulate.h"
#include "swingopt/summary.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void)
{
    printf("usage: swingopt inverse [--data FILE] [--model FILE.sd] [--out FILE.mot]\n"
           "                        [--plot FILE.png|svg] [--summary FILE.json]\n\n"
           "Inverse dynamics (recursive Newton-Euler) of the swing at every sample: the\n"
           "generalized forces pelvis_tx_torque, pelvis_ty_torque (N), pelvis_rotation_torque,\n"
           "hip_angle_torque, knee_angle_torque, ankle_angle_torque (N m) that reproduce the\n"
           "data's q, u and udot.  The pelvis forces are the net external force and moment\n"
           "that the rest of the body (and the ground) must apply to the leg.\n\n"
           "  --data FILE       swing kinematics (.mot/.sto/.dat with q, u, udot; default:\n"
           "                    the built-in synthetic swing data/gait_swing.mot)\n"
           "  --side r|l        OpenSim column side (default r)\n"
           "  --map Q=COL,...   column overrides, e.g. hip_angle=hip_flexion_l\n"
           "  --model FILE.sd   model (default: built-in problems/leg_model.sd)\n"
           "  --out FILE.mot    output SIMM motion file (default results/inv_swing.mot)\n"
           "  --format F        simm or opensim (default: opensim for FILE.sto, else\n"
           "                    simm); opensim writes OpenSim's storage header (version=1,\n"
           "                    nRows, nColumns, inDegrees, endheader) and OpenSim's names\n"
           "                    for --side: hip_flexion_r_moment, pelvis_tx_force, ...\n"
           "  --plot FILE       joint torque plot (PNG or SVG by extension)\n"
           "  --summary FILE    JSON summary (peak and RMS torques per joint)\n"
           "  --quiet           no messages on stdout\n");
}

int cmd_inverse(int argc, char **argv)
{
    static const struct option opts[] = {
        {"data", required_argument, 0, 'd'},  {"model", required_argument, 0, 'm'},
        {"out", required_argument, 0, 'o'}, {"format", required_argument, 0, 'F'},   {"plot", required_argument, 0, 'p'},
        {"summary", required_argument, 0, 's'}, {"side", required_argument, 0, 'S'},
        {"map", required_argument, 0, 'M'},   {"quiet", no_argument, 0, 'q'},
        {"help", no_argument, 0, 'h'},        {0, 0, 0, 0}};
    cli_inputs in = {0};
    so_write_opts wfmt = {0};
    const char *out = "results/inv_swing.mot", *plot = NULL,
               *summary = NULL;
    int c, rc;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'F':
            if ((rc = cli_parse_format("inverse", optarg, &wfmt))) return rc;
            break;
        case 'p': plot = optarg; break;
        case 's': summary = optarg; break;
        case 'h': help(); return 0;
        default:
            if (cli_input_option("inverse", c, optarg, &in, &rc)) {
                if (rc) return rc;
                break;
            }
            return cli_usage("inverse", "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage("inverse", "unexpected argument '%s'", argv[optind]);
    if (plot && !so_plot_device_for(plot))
        return cli_usage("inverse", "--plot '%s': cannot tell the plot format from the extension "
                              "(use .png, .svg or .pdf)", plot);
    double wall0 = so_wall_seconds();
    so_model *m = NULL;
    so_swing *s = NULL;
    if ((rc = cli_load_model("inverse", in.model, &m))) return rc;
    if ((rc = cli_load_swing("inverse", m, in.data, &in.map, &s))) {
        so_model_free(m);
        return rc;
    }
    so_error err = {0};
    int n = m->ndof;
    double *tau = calloc((size_t)s->n * n, sizeof *tau);
    so_motion *mo = NULL;
    rc = tau ? so_swing_inverse(m, s, tau, &err) : so_error_set(&err, SO_ENUMERIC, "out of memory");
    if (!rc) {
        mo = so_swing_to_motion(m, s, 1, 1, tau);
        if (!mo) rc = so_error_set(&err, SO_ENUMERIC, "out of memory");
    }
    if (!rc) {
        snprintf(mo->name, sizeof mo->name, "inv_swing");
        wfmt.side = in.map.side;
        rc = so_motion_write(out, mo, &wfmt, &err);
    }
    if (!rc && plot) rc = so_plot_torques(plot, mo, NULL, &err);
    double peak[SO_MAX_DOF] = {0}, rms[SO_MAX_DOF] = {0};
    int tpeak[SO_MAX_DOF] = {0};
    if (!rc) {
        for (int k = 0; k < s->n; k++)
            for (int i = 0; i < n; i++) {
                double x = tau[(size_t)k * n + i];
                rms[i] += x * x;
                if (fabs(x) > fabs(peak[i])) { peak[i] = x; tpeak[i] = k; }
            }
        for (int i = 0; i < n; i++) rms[i] = sqrt(rms[i] / s->n);
        if (!cli_quiet) {
            printf("inverse dynamics of %s: %d samples, %.3f s to %.3f s\n", s->source, s->n, s->t[0],
                   s->t[s->n - 1]);
            printf("  %-24s %12s %10s %12s\n", "generalized force", "peak", "at t (s)", "RMS");
            for (int i = 0; i < n; i++) {
                const char *unit = m->dof_kind[i] == SO_AXIS_TRANS ? "N" : "N m";
                printf("  %-24s %8.2f %-3s %10.3f %8.2f %-3s\n", m->dof_name[i], peak[i], unit,
                       s->t[tpeak[i]], rms[i], unit);
            }
            printf("wrote %s\n", out);
            if (plot) printf("wrote %s\n", plot);
        }
    }
    if (!rc && summary) {
        so_summary *js = so_summary_create();
        so_summary_set_string(js, "status", "ok", &err);
        so_summary_set_string(js, "command", "inverse", &err);
        so_summary_set_string(js, "data", s->source, &err);
        so_summary_set_int(js, "rows", s->n, &err);
        for (int i = 0; i < n; i++) {
            char path[128];
            snprintf(path, sizeof path, "peak_torque.%s", m->dof_name[i]);
            so_summary_set_number(js, path, peak[i], &err);
            snprintf(path, sizeof path, "torque_rms.%s", m->dof_name[i]);
            so_summary_set_number(js, path, rms[i], &err);
            snprintf(path, sizeof path, "peak_time_s.%s", m->dof_name[i]);
            so_summary_set_number(js, path, s->t[tpeak[i]], &err);
        }
        so_summary_set_number(js, "wall_seconds", so_wall_seconds() - wall0, &err);
        rc = so_summary_write(js, summary, &err);
        so_summary_free(js);
    }
    if (rc) cli_fail("inverse", &err);
    so_motion_free(mo);
    free(tau);
    so_swing_free(s);
    so_model_free(m);
    return rc;
}
