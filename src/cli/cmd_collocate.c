/* swingopt collocate: minimal hip/knee torques that follow the data, by
 * direct collocation with Ipopt (swingopt/collocate.h). */
#include "cli.h"
#include "swingopt/collocate.h"
#include "swingopt/ligament.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"
#include "swingopt/plot_collocate.h"
#include "swingopt/summary.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "collocate"

static void help(void)
{
    printf(
        "usage: swingopt collocate [--data FILE] [--model FILE.sd] [--nodes N]\n"
        "                          [--scheme trapezoidal|hermite-simpson] [--track-weight W]\n"
        "                          [--free hip,knee[,ankle]] [--ligament knee]\n"
        "                          [--torque-bound T] [--fix-initial] [--fix-final]\n"
        "                          [--out FILE.mot] [--plot FILE] [--summary FILE.json]\n\n"
        "Direct collocation of the swing with Ipopt: find the free joints' torques\n"
        "tau(t) and motion q(t) that minimise\n\n"
        "    J = int sum tau^2 dt  +  W int sum (q - q_data)^2 dt      (N m, rad, s)\n\n"
        "subject to the equations of motion M(q) udot + c(q, u) = tau (+ ligament) at\n"
        "every collocation point.  The pelvis (and the ankle unless freed) follows the\n"
        "data.  The initial guess is the data and its inverse dynamics.  Small W: a\n"
        "nearly passive swing; large W: the inverse-dynamics torques.\n\n"
        "  --data FILE        swing kinematics (q, u, udot; default: the built-in swing)\n"
        "  --side r|l, --map Q=COL,...   column mapping, as for swingopt inverse\n"
        "  --model FILE.sd    model (default: the built-in leg)\n"
        "  --nodes N          mesh nodes, N - 1 equal intervals (default 101); Hermite-\n"
        "                     Simpson adds the N - 1 midpoints as collocation points\n"
        "  --scheme S         trapezoidal (2nd order) or hermite-simpson (4th order;\n"
        "                     default)\n"
        "  --track-weight W   W in N^2 m^2 / rad^2 (default 1e6); W <= 1e10 converges\n"
        "                     to Ipopt's tolerance, beyond that rounding limits it\n"
        "  --free LIST        torque-driven coordinates (default hip,knee; names or\n"
        "                     hip, knee, ankle)\n"
        "  --ligament knee    add the passive knee moment of ligament.h (exponential\n"
        "                     stops and damping); the torques are then on top of it\n"
        "  --torque-bound T   |tau| <= T N m at every point (default: no bound)\n"
        "  --fix-initial      free coordinates' q and u at t0 fixed to the data\n"
        "  --fix-final        ... and at the end (default: both ends free; a free end\n"
        "                     has zero optimal torque, the natural boundary condition)\n"
        "  --hessian H        exact (default: Newton; the dynamics' second derivatives\n"
        "                     from complex-step first derivatives) or lbfgs (Ipopt's\n"
        "                     limited-memory quasi-Newton)\n"
        "  --derivatives D    cs (complex step, exact; default) or fd (central finite\n"
        "                     differences, the fallback)\n"
        "  --tol X            Ipopt tol and constr_viol_tol (default 1e-8)\n"
        "  --max-iter K       Ipopt iteration limit (default 500)\n"
        "  --derivative-test first|second   run Ipopt's derivative checker at the\n"
        "                     initial guess, report flagged entries, then solve\n"
        "  --verify           forward-simulate (CVODES) the free joints driven by the\n"
        "                     collocation torques, interpolated as the scheme implies,\n"
        "                     and report the deviation from the collocation trajectory\n"
        "  --out FILE.mot     q, q_vel, q_acc, q_torque at the collocation points (SIMM\n"
        "                     motion file; default results/collocate_swing.mot)\n"
        "  --plot FILE        torques against inverse dynamics and angles against the\n"
        "                     data (PNG/SVG/PDF; default results/collocate_swing.png;\n"
        "                     'none' for no plot)\n"
        "  --summary FILE     JSON: status, iterations, objective, constraint_violation,\n"
        "                     rms_error_deg, peak_torque_nm, torque_rms_nm, nodes,\n"
        "                     scheme, wall_seconds, ...\n"
        "  --verbose          Ipopt's iteration log on stdout\n"
        "  --quiet            no messages on stdout\n"
        "exit status: 0 converged; 1 Ipopt failed or stopped early (outputs then hold the\n"
        "best iterate, labelled NOT_CONVERGED); 2 bad input or usage; 3 interrupted by\n"
        "SIGINT/SIGTERM: Ipopt stops at its next iteration and the best iterate is\n"
        "written, labelled INTERRUPTED (a second signal stops at once)\n");
}

static const char *status_word(const so_colloc_result *r)
{
    return r->converged ? "converged" : r->interrupted ? "interrupted" : "not_converged";
}

/* The figure (plot_collocate.h), titled with the scheme, N and W. */
static int write_plot(const char *path, const so_model *m, const so_colloc_result *r, double W,
                      so_error *err)
{
    char title[256];
    snprintf(title, sizeof title, "%s, N = %d, W = %.3g%s", so_colloc_scheme_name(r->scheme), r->nodes, W,
             r->ligaments.n ? ", ligament" : "");
    return so_plot_collocation(path, m, r, title, err);
}

static int write_summary(const char *path, const so_model *m, const so_colloc_opts *o,
                         const so_colloc_result *r, const so_colloc_check *chk, so_error *err)
{
    so_summary *js = so_summary_create();
    if (!js) return so_error_set(err, SO_ENUMERIC, "out of memory");
    const int n = r->traj.ndof;
    const char *names[SO_MAX_DOF];
    double v[8][SO_MAX_DOF];
    int nf = 0;
    for (int i = 0; i < n; i++)
        if (r->free[i]) {
            names[nf] = m->dof_name[i];
            v[0][nf] = r->rms_error_deg[i];
            v[1][nf] = r->max_error_deg[i];
            v[2][nf] = r->peak_torque[i];
            v[3][nf] = r->torque_rms[i];
            v[4][nf] = r->id_rms[i];
            v[5][nf] = r->id_max_diff[i];
            if (chk) {
                v[6][nf] = chk->max_dev_deg[i];
                v[7][nf] = chk->rms_dev_deg[i];
            }
            nf++;
        }
    int rc = 0;
    rc |= so_summary_set_string(js, "command", "collocate", err);
    rc |= so_summary_set_string(js, "status", status_word(r), err);
    rc |= so_summary_set_string(js, "ipopt_status", r->ipopt_message, err);
    rc |= so_summary_set_string(js, "point", r->point, err);
    rc |= so_summary_set_int(js, "iterations", r->iterations, err);
    rc |= so_summary_set_number(js, "objective", r->objective, err);
    rc |= so_summary_set_number(js, "torque_term", r->torque_term, err);
    rc |= so_summary_set_number(js, "track_term", r->track_term, err);
    rc |= so_summary_set_number(js, "constraint_violation", r->constraint_violation, err);
    rc |= so_summary_set_named(js, "rms_error_deg", nf, names, v[0], err);
    rc |= so_summary_set_named(js, "max_error_deg", nf, names, v[1], err);
    rc |= so_summary_set_named(js, "peak_torque_nm", nf, names, v[2], err);
    rc |= so_summary_set_named(js, "torque_rms_nm", nf, names, v[3], err);
    rc |= so_summary_set_named(js, "id_torque_rms_nm", nf, names, v[4], err);
    rc |= so_summary_set_named(js, "max_diff_from_id_nm", nf, names, v[5], err);
    rc |= so_summary_set_int(js, "nodes", r->nodes, err);
    rc |= so_summary_set_int(js, "collocation_points", r->traj.n, err);
    rc |= so_summary_set_string(js, "scheme", so_colloc_scheme_name(r->scheme), err);
    rc |= so_summary_set_number(js, "track_weight", o->track_weight, err);
    if (o->torque_bound > 0) rc |= so_summary_set_number(js, "torque_bound_nm", o->torque_bound, err);
    else rc |= so_summary_set_null(js, "torque_bound_nm", err);
    rc |= so_summary_set_bool(js, "fix_initial", o->fix_initial, err);
    rc |= so_summary_set_bool(js, "fix_final", o->fix_final, err);
    rc |= so_summary_set_bool(js, "ligament", r->ligaments.n > 0, err);
    rc |= so_summary_set_string(js, "hessian", o->hessian == SO_COLLOC_HESS_EXACT ? "exact" : "limited-memory", err);
    rc |= so_summary_set_string(js, "derivatives", o->deriv == SO_COLLOC_DERIV_CS ? "complex-step" : "finite-difference", err);
    if (o->derivative_test) rc |= so_summary_set_int(js, "derivative_check_flagged", r->derivative_errors, err);
    if (chk) {
        rc |= so_summary_set_named(js, "forward_check.max_dev_deg", nf, names, v[6], err);
        rc |= so_summary_set_named(js, "forward_check.rms_dev_deg", nf, names, v[7], err);
        rc |= so_summary_set_int(js, "forward_check.samples", chk->nsamples, err);
        rc |= so_summary_set_number(js, "forward_check.rtol", chk->rtol, err);
    }
    rc |= so_summary_set_number(js, "wall_seconds", r->wall_seconds, err);
    if (rc) {
        so_summary_free(js);
        return err && err->code ? err->code : SO_ENUMERIC;
    }
    rc = so_summary_write(js, path, err);
    so_summary_free(js);
    return rc;
}

int cmd_collocate(int argc, char **argv)
{
    static const struct option opts[] = {
        {"data", required_argument, 0, 'd'},        {"model", required_argument, 0, 'm'},
        {"nodes", required_argument, 0, CLI_KEY},       {"scheme", required_argument, 0, CLI_KEY},
        {"track-weight", required_argument, 0, CLI_KEY}, {"free", required_argument, 0, CLI_KEY},
        {"ligament", required_argument, 0, 'L'},    {"torque-bound", required_argument, 0, CLI_KEY},
        {"fix-initial", no_argument, 0, CLI_KEY},       {"fix-final", no_argument, 0, CLI_KEY},
        {"hessian", required_argument, 0, CLI_KEY},     {"derivatives", required_argument, 0, CLI_KEY},
        {"tol", required_argument, 0, CLI_KEY},         {"max-iter", required_argument, 0, CLI_KEY},
        {"derivative-test", required_argument, 0, CLI_KEY}, {"verify", no_argument, 0, 'V'},
        {"out", required_argument, 0, 'o'},         {"plot", required_argument, 0, 'p'},
        {"summary", required_argument, 0, 's'},     {"side", required_argument, 0, 'S'},
        {"map", required_argument, 0, 'M'},         {"verbose", no_argument, 0, 'v'},
        {"quiet", no_argument, 0, 'q'},             {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    const char *data = NULL, *model = NULL, *out = "results/collocate_swing.mot",
               *plot = "results/collocate_swing.png", *summary = NULL,
               *ligament = NULL;
    so_map_opts map = {0};
    so_colloc_opts o;
    so_colloc_defaults(&o); /* 101 nodes, Hermite-Simpson, W = 1e6 */
    int c, rc, verify = 0;
    optind = 1;
    opterr = 0;
    /* the collocation's own options: the library's keys (so_colloc_option,
     * as in a problem file), applied once the model is loaded */
    cli_keyvals kv = {0};
    int li = 0;
    while ((c = getopt_long(argc, argv, "h", opts, &li)) != -1) {
        switch (c) {
        case CLI_KEY:
            if ((rc = cli_keyval_option(CMD, &kv, &opts[li], optarg))) return rc;
            break;
        case 'd': data = optarg; break;
        case 'm': model = optarg; break;
        case 'L': ligament = optarg; break;
        case 'V': verify = 1; break;
        case 'o': out = optarg; break;
        case 'p': plot = strcmp(optarg, "none") ? optarg : NULL; break;
        case 's': summary = optarg; break;
        case 'S':
            if (strcmp(optarg, "r") && strcmp(optarg, "l"))
                return cli_usage(CMD, "--side must be r or l, not '%s'", optarg);
            map.side = optarg[0];
            break;
        case 'M': map.map = optarg; break;
        case 'v': o.print_level = 5; break;
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage(CMD, "unexpected argument '%s'", argv[optind]);

    so_model *m = NULL;
    so_traj *s = NULL;
    so_colloc_result r;
    memset(&r, 0, sizeof r);
    so_motion *mo = NULL;
    so_error err = {0};
    so_ligaments ligs;
    memset(&ligs, 0, sizeof ligs);
    so_colloc_check chk;
    int have_chk = 0;
    if ((rc = cli_load_model(CMD, model, map.side, &m))) return rc;
    for (int k = 0; k < kv.n; k++)
        if (so_colloc_option(&o, m, kv.key[k], kv.value[k], NULL, 0, &err)) {
            rc = cli_option_error(CMD, &err);
            goto out;
        }
    if ((rc = cli_load_swing(CMD, m, data, &map, &s))) goto out;
    if (ligament) {
        so_ligament_spec lspec;
        memset(&lspec, 0, sizeof lspec);
        if (so_ligament_option(&lspec, "ligament", ligament, NULL, 0, &err) ||
            so_ligament_build(m, &lspec, &ligs, NULL, &err)) {
            rc = cli_option_error(CMD, &err);
            goto out;
        }
        o.ligaments = ligs.n ? &ligs : NULL;
    }

    cli_interrupt_install(NULL);
    o.cancel = cli_cancelled;
    int solve_rc = so_collocate(m, s, &o, &r, &err);
    if (solve_rc == SO_EINPUT || !r.traj.t) {
        rc = solve_rc;
        goto fail;
    }
    so_error solve_err = err;
    memset(&err, 0, sizeof err);
    if (verify) {
        if ((rc = so_colloc_verify(m, s, &r, 0, 0, &chk, &err))) goto fail;
        have_chk = 1;
    }
    mo = so_traj_motion(m, &r.traj, "collocate_swing", SO_TRAJ_ALL);
    if (!mo) { rc = so_error_set(&err, SO_ENUMERIC, "out of memory"); goto fail; }
    snprintf(mo->name, sizeof mo->name, "%s",
             r.converged     ? "collocate_swing"
             : r.interrupted ? "collocate_swing_INTERRUPTED_best_iterate"
                             : "collocate_swing_NOT_CONVERGED_best_iterate");
    if ((rc = so_motion_write_simm(out, mo, &err))) goto fail;
    if (plot && (rc = write_plot(plot, m, &r, o.track_weight, &err))) goto fail;
    if (summary && (rc = write_summary(summary, m, &o, &r, have_chk ? &chk : NULL, &err))) goto fail;

    if (!cli_quiet) {
        printf("direct collocation, %s, %d nodes (%d collocation points), W = %g%s%s\n",
               so_colloc_scheme_name(r.scheme), r.nodes, r.traj.n, o.track_weight,
               o.fix_initial ? ", initial state fixed" : "", o.fix_final ? ", final state fixed" : "");
        printf("  Ipopt: %s after %d iterations, %.3f s (%s Hessian, %s derivatives)\n", r.ipopt_message,
               r.iterations, r.wall_seconds, o.hessian == SO_COLLOC_HESS_EXACT ? "exact" : "limited-memory",
               o.deriv == SO_COLLOC_DERIV_CS ? "complex-step" : "finite-difference");
        if (o.derivative_test)
            printf("  derivative checker: %d flagged entries\n", r.derivative_errors);
        printf("  objective %.6g (torque %.6g N^2 m^2 s, tracking %.6g rad^2 s), constraint violation %.2g\n",
               r.objective, r.torque_term, r.track_term, r.constraint_violation);
        printf("  %-14s %11s %11s %10s %10s %12s\n", "coordinate", "RMS err deg", "max err deg",
               "peak N m", "RMS N m", "ID RMS N m");
        for (int i = 0; i < m->ndof; i++)
            if (r.free[i])
                printf("  %-14s %11.4f %11.4f %10.3f %10.3f %12.3f\n", m->dof_name[i], r.rms_error_deg[i],
                       r.max_error_deg[i], r.peak_torque[i], r.torque_rms[i], r.id_rms[i]);
        if (have_chk) {
            printf("  forward simulation with the collocation torques (CVODES rtol %g): max deviation\n",
                   chk.rtol);
            for (int i = 0; i < m->ndof; i++)
                if (r.free[i])
                    printf("    %-14s %.3g deg, %.3g deg/s\n", m->dof_name[i], chk.max_dev_deg[i],
                           chk.max_dev_speed[i]);
        }
        if (!r.converged)
            printf("  %s: the outputs hold the %s\n", r.interrupted ? "INTERRUPTED" : "NOT CONVERGED", r.point);
        printf("wrote %s\n", out);
        if (plot) printf("wrote %s\n", plot);
        if (summary) printf("wrote %s\n", summary);
    }
    rc = solve_rc;
    if (rc) {
        err = solve_err;
        goto fail;
    }
    goto out;
fail:
    cli_fail(CMD, &err);
out:
    so_colloc_result_free(&r);
    so_motion_free(mo);
    so_traj_delete(s);
    so_model_free(m);
    return rc;
}
