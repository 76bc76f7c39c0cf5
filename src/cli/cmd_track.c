/* swingopt track: forward dynamics that follows the data, inverse-dynamics
 * feedforward plus computed-torque feedback (the lab's first stretch). */
#include "cli.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"
#include "swingopt/summary.h"
#include "swingopt/track.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void)
{
    printf(
        "usage: swingopt track [--data FILE] [--model FILE.sd]\n"
        "                      [--bandwidth HZ [--damping ZETA] | --gains KP,KD]\n"
        "                      [--torques consistent|sampled] [--prescribe LIST]\n"
        "                      [--init-vel-offset NAME=DEG_S,...] [--rtol X] [--atol X]\n"
        "                      [--out FILE.mot] [--plot FILE] [--plot-torques FILE]\n"
        "                      [--summary FILE.json]\n\n"
        "Forward dynamics (CVODES) that tracks the data: inverse-dynamics feedforward plus\n"
        "computed-torque feedback at every free coordinate,\n"
        "    tau = ID(q, u, udot_data - Kp e - Kd e'),   e = q - q_data,\n"
        "i.e. feedforward ID(q, u, udot_data) plus feedback torque M(q)(-Kp e - Kd e').\n"
        "With consistent feedforward every tracked coordinate then obeys exactly\n"
        "e'' + Kd e' + Kp e = 0 (decoupled, whatever the inertias).\n\n"
        "  --bandwidth HZ     natural frequency f of the error dynamics: wn = 2 pi f,\n"
        "                     Kp = wn^2, Kd = 2 zeta wn (default %g Hz; 0 = no feedback)\n"
        "  --damping ZETA     damping ratio (default 1: critically damped)\n"
        "  --gains KP,KD      gains on the acceleration, 1/s^2 and 1/s (instead of\n"
        "                     --bandwidth); the same for every coordinate\n"
        "  --torques SRC      feedforward:\n"
        "                       consistent  inverse dynamics at every integrator step from\n"
        "                                   the smooth interpolant of the data (default)\n"
        "                       sampled     inverse dynamics at the data samples, linearly\n"
        "                                   interpolated (the lab's torques); the feedback\n"
        "                                   then removes their drift\n"
        "  --prescribe LIST   coordinates that follow the data exactly, e.g.\n"
        "                     pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle; the others are\n"
        "                     free and tracked (default none: all six tracked, pelvis too)\n"
        "  --init-vel-offset LIST  start off the data: NAME=VALUE added to the initial\n"
        "                     speed, deg/s (m/s for tx, ty), to watch the error decay\n"
        "  --rtol X, --atol X integrator tolerances (default 1e-8, 1e-10)\n"
        "  --max-steps N      integrator steps allowed per output interval (200000)\n"
        "  --data, --side, --map, --model   as for swingopt inverse\n"
        "  --out FILE.mot     tracked motion with total <q>_torque and feedback\n"
        "                     <q>_feedback_torque columns (default results/track_swing.mot)\n"
        "  --plot FILE        hip/knee/ankle angles, data against the tracked motion\n"
        "  --plot-torques FILE  hip/knee/ankle total and feedback torques\n"
        "  --summary FILE     JSON: status, rms_error_deg, max_error_deg,\n"
        "                     feedback_torque_rms_nm, torque_rms_nm, feedback_share,\n"
        "                     bandwidth_hz, damping, kp, kd, rhs_evaluations, steps,\n"
        "                     wall_seconds\n"
        "  --quiet            no messages on stdout\n"
        "exit status 1 if the integrator fails, 2 on bad input\n",
        SO_TRACK_DEFAULT_BANDWIDTH_HZ);
}

/* The tracked motion with <q>_feedback_torque columns appended. */
static so_motion *track_motion(const so_model *m, const so_track_result *r)
{
    so_motion *base = so_traj_motion(m, &r->sim.traj, "track_swing", SO_TRAJ_ALL);
    if (!base) return NULL;
    int n = m->ndof, nc = base->ncol + n;
    char **labels = calloc((size_t)nc, sizeof *labels);
    char (*extra)[SO_NAME_LEN + 24] = calloc((size_t)n, sizeof *extra);
    so_motion *mo = NULL;
    if (labels && extra) {
        for (int c = 0; c < base->ncol; c++) labels[c] = base->label[c];
        for (int i = 0; i < n; i++) {
            snprintf(extra[i], sizeof extra[i], "%s_feedback_torque", m->dof_name[i]);
            labels[base->ncol + i] = extra[i];
        }
        mo = so_motion_create(base->nrow, nc, (const char *const *)labels);
    }
    if (mo) {
        for (int k = 0; k < base->nrow; k++) {
            for (int c = 0; c < base->ncol; c++) so_motion_set(mo, k, c, so_motion_get(base, k, c));
            for (int i = 0; i < n; i++)
                so_motion_set(mo, k, base->ncol + i, r->tau_fb[(size_t)k * n + i]);
        }
        mo->in_degrees = base->in_degrees;
        snprintf(mo->name, sizeof mo->name, "track_swing");
    }
    free(labels);
    free(extra);
    so_motion_free(base);
    return mo;
}

static int plot_torques(const char *path, const so_model *m, const so_track_result *r,
                        so_error *err)
{
    static const char *jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    static const char *yl[3] = {"hip (N m)", "knee (N m)", "ankle (N m)"};
    int n = m->ndof, np = 0;
    double *buf = malloc((size_t)6 * r->n * sizeof *buf);
    if (!buf) return so_error_set(err, SO_ENUMERIC, "out of memory");
    so_plot_line lines[3][2];
    so_plot_panel panels[3];
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, jn[j]);
        if (i < 0) continue;
        double *tot = buf + (size_t)(2 * np) * r->n, *fb = tot + r->n;
        for (int k = 0; k < r->n; k++) {
            tot[k] = r->sim.traj.tau[(size_t)k * n + i];
            fb[k] = r->tau_fb[(size_t)k * n + i];
        }
        lines[np][0] = (so_plot_line){r->sim.traj.t, tot, r->n, "total", 0, 0};
        lines[np][1] = (so_plot_line){r->sim.traj.t, fb, r->n, "feedback", 2, 0};
        panels[np] = (so_plot_panel){NULL, "time (s)", yl[j], lines[np], 2, np == 0, 0, 0};
        np++;
    }
    int rc = np ? so_plot_panels(path, panels, np, NULL, err)
                : so_error_set(err, SO_EINPUT, "the model has no hip/knee/ankle coordinates");
    free(buf);
    return rc;
}

int cmd_track(int argc, char **argv)
{
    static const struct option opts[] = {
        {"data", required_argument, 0, 'd'},      {"model", required_argument, 0, 'm'},
        {"torques", required_argument, 0, CLI_KEY},   {"prescribe", required_argument, 0, CLI_KEY},
        {"bandwidth", required_argument, 0, CLI_KEY}, {"damping", required_argument, 0, CLI_KEY},
        {"gains", required_argument, 0, CLI_KEY},     {"init-vel-offset", required_argument, 0, CLI_KEY},
        {"rtol", required_argument, 0, CLI_KEY},      {"atol", required_argument, 0, CLI_KEY},
        {"out", required_argument, 0, 'o'},       {"plot", required_argument, 0, 'p'},
        {"plot-torques", required_argument, 0, 'T'}, {"summary", required_argument, 0, 's'},
        {"side", required_argument, 0, 'S'},      {"map", required_argument, 0, 'M'},
        {"quiet", no_argument, 0, 'q'},           {"max-steps", required_argument, 0, CLI_KEY},
        {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
    cli_inputs in = {0};
    const char *out = "results/track_swing.mot", *plot = NULL, *plot_tau = NULL, *summary = NULL;
    /* the tracking's own options: the library's keys (so_track_option, as
     * in a problem file), applied once the model is loaded */
    cli_keyvals kv = {0};
    so_track_opts o;
    so_track_defaults(&o);
    int c, rc;
    optind = 1;
    opterr = 0;
    int li = 0;
    while ((c = getopt_long(argc, argv, "h", opts, &li)) != -1) {
        switch (c) {
        case CLI_KEY:
            if ((rc = cli_keyval_option("track", &kv, &opts[li], optarg))) return rc;
            break;
        case 'o': out = optarg; break;
        case 'p': plot = optarg; break;
        case 'T': plot_tau = optarg; break;
        case 's': summary = optarg; break;
        case 'h': help(); return 0;
        default:
            if (cli_input_option("track", c, optarg, &in, &rc)) {
                if (rc) return rc;
                break;
            }
            return cli_usage("track", "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage("track", "unexpected argument '%s'", argv[optind]);
    const char *const plots[2] = {plot, plot_tau};
    for (int k = 0; k < 2; k++)
        if (plots[k] && !so_plot_device_for(plots[k]))
            return cli_usage("track", "%s '%s': cannot tell the plot format from the extension "
                                      "(use .png, .svg or .pdf)", k ? "--plot-torques" : "--plot", plots[k]);

    so_model *m = NULL;
    so_traj *s = NULL;
    so_track_result r = {0};
    so_motion *mo = NULL, *dmo = NULL;
    so_error err = {0};
    if ((rc = cli_load_model("track", in.model, in.map.side, &m))) return rc;
    for (int k = 0; k < kv.n; k++)
        if (so_track_option(&o, m, kv.key[k], kv.value[k], NULL, 0, &err)) {
            rc = cli_option_error("track", &err);
            goto out;
        }
    if (so_track_check_options(&o, m, NULL, &err)) {
        rc = cli_option_error("track", &err);
        goto out;
    }
    if ((rc = cli_load_swing("track", m, in.data, &in.map, &s))) goto out;
    if ((rc = so_track(m, s, &o, &r, &err))) goto fail;
    if (!(mo = track_motion(m, &r))) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
    if ((rc = so_motion_write_simm(out, mo, &err))) goto fail;
    if (plot) {
        dmo = so_traj_motion(m, s, NULL, 0);
        if (!dmo) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
        const so_motion *list[2] = {dmo, mo};
        const char *labels[2] = {"data", "tracked"};
        if ((rc = so_plot_angles(plot, list, labels, 2, NULL, &err))) goto fail;
    }
    if (plot_tau && (rc = plot_torques(plot_tau, m, &r, &err))) goto fail;

    const char *jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    double jr[3], jm[3], jfb[3], jtau[3], jshare[3];
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, jn[j]);
        jr[j] = i >= 0 ? r.rms_err[i] * (180.0 / M_PI) : NAN;
        jm[j] = i >= 0 ? r.max_err[i] * (180.0 / M_PI) : NAN;
        jfb[j] = i >= 0 ? r.fb_rms[i] : NAN;
        jtau[j] = i >= 0 ? r.tau_rms[i] : NAN;
        jshare[j] = i >= 0 ? r.fb_share[i] : NAN;
    }
    if (!cli_quiet) {
        printf("tracking (CVODES, rtol %g, atol %g), feedforward: %s, computed-torque feedback\n",
               o.rtol, o.atol,
               o.feedforward == SO_DRIVE_CONSISTENT ? "consistent inverse dynamics at every step"
                                                    : "sampled inverse dynamics, interpolated");
        printf("  Kp %.6g 1/s^2, Kd %.6g 1/s (natural frequency %.4g Hz, damping ratio %.3g)\n", r.kp,
               r.kd, r.bandwidth_hz, r.zeta);
        printf("  %ld steps, %ld right-hand-side evaluations, %.3f s\n", r.sim.steps, r.sim.rhs_evals,
               r.sim.wall_seconds);
        printf("  %-16s %12s %12s %14s %12s %9s\n", "coordinate", "RMS err", "max err", "feedback RMS",
               "total RMS", "share");
        for (int i = 0; i < m->ndof; i++) {
            int rot = m->dof_kind[i] == SO_AXIS_ROT;
            double sc = rot ? 180 / M_PI : 1.0;
            if (o.prescribed[i]) {
                printf("  %-16s %12s %12s %14s %9.4g %-2s %9s\n", m->dof_name[i], "prescribed", "", "",
                       r.tau_rms[i], rot ? "Nm" : "N", "");
                continue;
            }
            printf("  %-16s %8.2e %-3s %8.2e %-3s %11.4g %-2s %9.4g %-2s %9.3g\n", m->dof_name[i],
                   r.rms_err[i] * sc, rot ? "deg" : "m", r.max_err[i] * sc, rot ? "deg" : "m",
                   r.fb_rms[i], rot ? "Nm" : "N", r.tau_rms[i], rot ? "Nm" : "N", r.fb_share[i]);
        }
        printf("wrote %s\n", out);
        if (plot) printf("wrote %s\n", plot);
        if (plot_tau) printf("wrote %s\n", plot_tau);
    }
    if (summary) {
        so_summary *js = so_summary_create();
        if (!js) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
        so_summary_set_string(js, "status", "ok", &err);
        so_summary_set_string(js, "command", "track", &err);
        so_summary_set_string(js, "torques", o.feedforward == SO_DRIVE_CONSISTENT ? "consistent" : "sampled",
                              &err);
        so_summary_set_joints(js, "rms_error_deg", jr, &err);
        so_summary_set_joints(js, "max_error_deg", jm, &err);
        so_summary_set_joints(js, "feedback_torque_rms_nm", jfb, &err);
        so_summary_set_joints(js, "torque_rms_nm", jtau, &err);
        so_summary_set_joints(js, "feedback_share", jshare, &err);
        so_summary_set_number(js, "bandwidth_hz", r.bandwidth_hz, &err);
        so_summary_set_number(js, "damping", r.zeta, &err);
        so_summary_set_number(js, "kp", r.kp, &err);
        so_summary_set_number(js, "kd", r.kd, &err);
        char plist[1024] = "";
        for (int i = 0; i < m->ndof; i++)
            if (o.prescribed[i]) {
                if (plist[0]) strncat(plist, ",", sizeof plist - strlen(plist) - 1);
                strncat(plist, m->dof_name[i], sizeof plist - strlen(plist) - 1);
            }
        so_summary_set_string(js, "prescribed", plist, &err);
        so_summary_set_int(js, "rhs_evaluations", r.sim.rhs_evals, &err);
        so_summary_set_int(js, "steps", r.sim.steps, &err);
        so_summary_set_number(js, "rtol", o.rtol, &err);
        so_summary_set_number(js, "atol", o.atol, &err);
        so_summary_set_number(js, "wall_seconds", r.sim.wall_seconds, &err);
        rc = so_summary_write(js, summary, &err);
        so_summary_free(js);
        if (rc) goto fail;
    }
    goto out;
fail:
    cli_fail("track", &err);
out:
    so_track_result_free(&r);
    so_motion_free(mo);
    so_motion_free(dmo);
    so_traj_delete(s);
    so_model_free(m);
    return rc;
}
