/* swingopt forward: integrate the swing forward from the data's initial
 * state with sampled or consistent torques (CVODES). */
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
    printf(
        "usage: swingopt forward [--data FILE] [--model FILE.sd]\n"
        "                        [--torques sampled|consistent|FILE.mot]\n"
        "                        [--prescribe LIST] [--passive LIST] [--init-vel NAME=DEG_S,...]\n"
        "                        [--rtol X] [--atol X] [--out FILE.mot] [--plot FILE]\n"
        "                        [--summary FILE.json]\n\n"
        "Forward dynamics with SUNDIALS CVODES from the data's initial state, and the joint\n"
        "angle error against the data.\n\n"
        "  --torques SRC      generalized forces at the free coordinates:\n"
        "                       sampled     inverse dynamics at the data samples, linearly\n"
        "                                   interpolated between them (the lab's main.c;\n"
        "                                   default)\n"
        "                       FILE.mot    the <q>_torque columns of a file such as\n"
        "                                   results/inv_swing.mot, linearly interpolated\n"
        "                       consistent  inverse dynamics evaluated at every integrator\n"
        "                                   step from the smooth interpolant of the data\n"
        "                                   (Risher et al. 1997)\n"
        "  --prescribe LIST   coordinates that follow the data (q, u, udot), e.g.\n"
        "                     pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle (default none)\n"
        "  --passive LIST     free coordinates with zero torque, e.g. hip_angle,knee_angle\n"
        "  --init-vel LIST    initial speed overrides, NAME=VALUE in deg/s (m/s for tx, ty)\n"
        "  --rtol X, --atol X integrator tolerances (default 1e-8, 1e-10)\n"
        "  --max-steps N      integrator steps allowed per output interval (200000)\n"
        "  --data, --side, --map, --model   as for swingopt inverse\n"
        "  --out FILE.mot     output (default results/for_swing.mot)\n"
        "  --format F         simm or opensim (default: opensim for FILE.sto, else\n"
        "                     simm); opensim: OpenSim's storage header and names\n"
        "  --plot FILE        hip/knee/ankle angles, data against simulation (PNG/SVG)\n"
        "  --summary FILE     JSON: status, rms_error_deg, max_error_deg, rhs_evaluations,\n"
        "                     steps, wall_seconds\n"
        "  --quiet            no messages on stdout\n"
        "exit status 1 if the integrator fails (the message says when and what was tried)\n");
}

/* read <q>_torque columns of a motion file into samples */
static int read_torques(const so_model *m, const char *path, double **tt, double **tau, int *n,
                        so_error *err)
{
    so_motion *mo = NULL;
    int rc = so_motion_read(path, NULL, &mo, err);
    if (!rc) rc = so_motion_torques(m, mo, path, tt, tau, n, err);
    so_motion_free(mo);
    return rc;
}


int cmd_forward(int argc, char **argv)
{
    static const struct option opts[] = {
        {"data", required_argument, 0, 'd'},     {"model", required_argument, 0, 'm'},
        {"torques", required_argument, 0, 't'},  {"prescribe", required_argument, 0, CLI_KEY},
        {"passive", required_argument, 0, CLI_KEY},  {"init-vel", required_argument, 0, CLI_KEY},
        {"rtol", required_argument, 0, CLI_KEY},     {"atol", required_argument, 0, CLI_KEY},
        {"out", required_argument, 0, 'o'}, {"format", required_argument, 0, 'F'},      {"plot", required_argument, 0, 'p'},
        {"summary", required_argument, 0, 's'},  {"side", required_argument, 0, 'S'},
        {"map", required_argument, 0, 'M'},      {"quiet", no_argument, 0, 'q'},
        {"max-steps", required_argument, 0, CLI_KEY}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    cli_inputs in = {0};
    so_write_opts wfmt = {0};
    const char *out = "results/for_swing.mot", *plot = NULL, *summary = NULL, *torques = "sampled";
    /* the simulation's own options: the library's keys (so_sim_option, as
     * in a problem file), applied once the model is loaded */
    cli_keyvals kv = {0};
    so_sim_opts o;
    so_sim_defaults(&o);
    int c, rc;
    optind = 1;
    opterr = 0;
    int li = 0;
    while ((c = getopt_long(argc, argv, "h", opts, &li)) != -1) {
        switch (c) {
        case CLI_KEY:
            if ((rc = cli_keyval_option("forward", &kv, &opts[li], optarg))) return rc;
            break;
        case 't': torques = optarg; break;
        case 'o': out = optarg; break;
        case 'F':
            if ((rc = cli_parse_format("forward", optarg, &wfmt))) return rc;
            break;
        case 'p': plot = optarg; break;
        case 's': summary = optarg; break;
        case 'h': help(); return 0;
        default:
            if (cli_input_option("forward", c, optarg, &in, &rc)) {
                if (rc) return rc;
                break;
            }
            return cli_usage("forward", "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage("forward", "unexpected argument '%s'", argv[optind]);
    if (plot && !so_plot_device_for(plot))
        return cli_usage("forward", "--plot '%s': cannot tell the plot format from the extension "
                              "(use .png, .svg or .pdf)", plot);
    so_model *m = NULL;
    so_swing *s = NULL;
    double *tt = NULL, *tau = NULL;
    so_sim_result r = {0};
    so_motion *mo = NULL, *dmo = NULL;
    so_error err = {0};
    if ((rc = cli_load_model("forward", in.model, &m))) return rc;
    for (int k = 0; k < kv.n; k++)
        if (so_sim_option(&o, m, kv.key[k], kv.value[k], NULL, 0, &err)) {
            rc = cli_option_error("forward", &err);
            goto out;
        }
    if (so_sim_check_options(&o, m, NULL, &err)) {
        rc = cli_option_error("forward", &err);
        goto out;
    }
    if ((rc = cli_load_swing("forward", m, in.data, &in.map, &s))) goto out;
    int nt = 0;
    if (!strcmp(torques, "consistent")) {
        o.drive = SO_DRIVE_CONSISTENT;
    } else if (!strcmp(torques, "sampled")) {
        o.drive = SO_DRIVE_SAMPLED;
        nt = s->n;
        tt = malloc((size_t)s->n * sizeof *tt);
        tau = malloc((size_t)s->n * m->ndof * sizeof *tau);
        if (!tt || !tau) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
        memcpy(tt, s->t, (size_t)s->n * sizeof *tt);
        if ((rc = so_swing_inverse(m, s, tau, &err))) goto fail;
    } else {
        o.drive = SO_DRIVE_SAMPLED;
        if ((rc = read_torques(m, torques, &tt, &tau, &nt, &err))) goto fail;
    }
    o.ntau = nt;
    o.tau_t = tt;
    o.tau = tau;
    if ((rc = so_simulate(m, s, &o, &r, &err))) goto fail;
    if (!(mo = so_sim_motion(m, &r, "for_swing"))) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
    wfmt.side = in.map.side;
    if ((rc = so_motion_write(out, mo, &wfmt, &err))) goto fail;
    double rms[SO_MAX_DOF], mx[SO_MAX_DOF];
    so_sim_error(m, s, &r, rms, mx);
    if (plot) {
        dmo = so_swing_to_motion(m, s, 0, 0, NULL);
        const so_motion *list[2] = {dmo, mo};
        const char *labels[2] = {"data", out};
        if ((rc = so_plot_angles(plot, list, labels, 2, NULL, &err))) goto fail;
    }
    const char *jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    double jr[3], jm[3];
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, jn[j]);
        jr[j] = i >= 0 ? rms[i] * (180.0 / M_PI) : NAN;
        jm[j] = i >= 0 ? mx[i] * (180.0 / M_PI) : NAN;
    }
    if (!cli_quiet) {
        printf("forward dynamics (CVODES, rtol %g, atol %g), torques: %s\n", o.rtol, o.atol,
               o.drive == SO_DRIVE_CONSISTENT ? "consistent inverse dynamics at every step" : torques);
        printf("  %ld steps, %ld right-hand-side evaluations, %.3f s\n", r.steps, r.rhs_evals, r.wall_seconds);
        printf("  angle error against the data   RMS (deg)   max (deg)\n");
        for (int j = 0; j < 3; j++) printf("    %-28s %9.4f %11.4f\n", jn[j], jr[j], jm[j]);
        printf("wrote %s\n", out);
        if (plot) printf("wrote %s\n", plot);
    }
    if (summary) {
        so_summary *js = so_summary_create();
        so_summary_set_string(js, "status", "ok", &err);
        so_summary_set_string(js, "command", "forward", &err);
        so_summary_set_string(js, "torques", o.drive == SO_DRIVE_CONSISTENT ? "consistent" : torques, &err);
        so_summary_set_joints(js, "rms_error_deg", jr, &err);
        so_summary_set_joints(js, "max_error_deg", jm, &err);
        so_summary_set_int(js, "rhs_evaluations", r.rhs_evals, &err);
        so_summary_set_int(js, "steps", r.steps, &err);
        so_summary_set_number(js, "rtol", o.rtol, &err);
        so_summary_set_number(js, "atol", o.atol, &err);
        so_summary_set_number(js, "wall_seconds", r.wall_seconds, &err);
        rc = so_summary_write(js, summary, &err);
        so_summary_free(js);
        if (rc) goto fail;
    }
    goto out;
fail:
    cli_fail("forward", &err);
out:
    so_sim_result_free(&r);
    so_motion_free(mo);
    so_motion_free(dmo);
    free(tt);
    free(tau);
    so_swing_free(s);
    so_model_free(m);
    return rc;
}
