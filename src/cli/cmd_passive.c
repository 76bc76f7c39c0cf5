/* swingopt passive: the initial hip and knee velocities that make a
 * torque-free leg (pelvis and ankle prescribed) follow the measured swing.
 * Argument parsing, one so_passive call, output. */
#include "cli.h"
#include "swingopt/ligament.h"
#include "swingopt/motion.h"
#include "swingopt/passive.h"
#include "swingopt/plot.h"
#include "swingopt/summary.h"

#include <cjson/cJSON.h>
#include <getopt.h>
#include <math.h>
#include <nlopt.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "passive"
#define DEG (180.0 / M_PI)

static void help(void)
{
    printf(
        "usage: swingopt passive [--data FILE] [--model FILE.sd] [--out FILE.mot]\n"
        "                        [--plot FILE.png|svg|none] [--summary FILE.json] [options]\n\n"
        "The lab's passive swing: pelvis (tx, ty, rotation) and ankle follow the data\n"
        "(positions, speeds and accelerations at every integrator step, as sdpres and\n"
        "sdpresacc did); hip and knee are free with zero joint torque.  NLopt searches\n"
        "the initial hip and knee angular velocities that minimise the joint-angle\n"
        "error against the data over the swing; the initial angles are the data's.\n\n"
        "Objective: the weighted mean square of the free joints' angle errors over\n"
        "all samples, plus an optional end-of-swing term; reported as its square\n"
        "root in degrees (by default the RMS of the hip and knee errors).\n"
        "Gradients: CVODES forward sensitivities of the trajectory with respect to\n"
        "the initial velocities (exact to integration tolerance).\n"
        "Search: (1) a coarse grid over the bounds at loose tolerance; (2) a local\n"
        "search (--algorithm) from each grid point lower than all its neighbours\n"
        "(see --starts); results within 0.02 rad/s are one local minimum; (3) the\n"
        "best minimum polished at --rtol (then, if NLopt stops short, up to 4\n"
        "quasi-Newton steps on the exact gradient, and 4 more at rtol/10).\n"
        "Converged means the Gauss-Newton step H^-1 g at the result (H from the\n"
        "sensitivities) is below --step-tol.\n\n"
        "input and output:\n"
        "  --data FILE        swing kinematics with q, u, udot (.mot/.sto/.dat; default\n"
        "                     the built-in synthetic swing data/gait_swing.mot), e.g.\n"
        "                     the output of swingopt prepare\n"
        "  --side r|l         OpenSim column side (r)\n"
        "  --map Q=COL,...    column overrides\n"
        "  --model FILE.sd    model (built-in problems/leg_model.sd)\n"
        "  --out FILE.mot     best passive simulation, SIMM motion file with q, _vel,\n"
        "                     _acc and _torque (the prescribed coordinates' generalized\n"
        "                     forces; ligament moments at free joints)\n"
        "                     (default results/for_pass_swing.mot)\n"
        "  --plot FILE        overlay of passive and measured hip, knee and ankle angles\n"
        "                     (default: --out with .png; 'none' for no plot)\n"
        "  --summary FILE     JSON summary\n"
        "  --quiet            no progress on stderr, no report on stdout\n\n"
        "problem:\n"
        "  --free LIST        passive joints whose initial velocity is searched\n"
        "                     (hip,knee; --free hip,knee,ankle frees the ankle too)\n"
        "  --weights Q=W,...  objective weight per joint (1 for each free joint)\n"
        "  --end-weight W     weight of the squared angle errors at the last sample,\n"
        "                     relative to the mean over all samples (0)\n"
        "  --ligament knee    add a passive knee moment that stops hyperextension:\n"
        "                     tau = -k exp(s (q - limit)) + (flexion stop) - c u, with\n"
        "                     the constants of Anderson & Pandy as used by Falisse et\n"
        "                     al. 2019 (J R Soc Interface 16:20190402): k 6.09 N m,\n"
        "                     s 33.94 /rad, limit 7.4 deg of hyperextension, damping\n"
        "                     0.1 N m s/rad (see include/swingopt/ligament.h)\n"
        "  --ligament-model M anderson (default) or riener: the hyperextension term of\n"
        "                     Riener & Edrich 1999 (J Biomech 32:539), k 9.21 N m at\n"
        "                     limit 0 deg, s 8.59 /rad, no damping\n"
        "  --ligament-k NM    moment at the limit (N m)\n"
        "  --ligament-shape S exponential rate (1/rad)\n"
        "  --ligament-limit D hyperextension limit (deg of knee_angle, extension > 0)\n"
        "  --ligament-damping C  knee damping (N m s/rad)\n\n"
        "search:\n"
        "  --algorithm NAME   NLopt local algorithm (LD_SLSQP); gradient-based LD_*\n"
        "                     (LD_SLSQP, LD_LBFGS, LD_MMA, ...) or derivative-free LN_*\n"
        "                     (LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA)\n"
        "  --global grid|none grid: stages 1-3 (default); none: one local search\n"
        "                     from --start (default: the data's initial velocities)\n"
        "  --bounds LO,HI     bounds on every initial velocity, deg/s (-1000,1000)\n"
        "  --start Q=V,...    start of --global none, deg/s\n"
        "  --grid N           grid points per free joint (7: 49 points for 2 joints,\n"
        "                     343 for 3)\n"
        "  --starts N         at least N local searches: the grid points lower than\n"
        "                     their neighbours (at most --max-starts), then other low\n"
        "                     grid points that are not neighbours of a start (default\n"
        "                     2 for two free joints, run in parallel; 4 for three)\n"
        "  --max-starts N     grid minima searched at most (3)\n"
        "  --rtol-grid R      CVODES relative tolerance of the grid (1e-3)\n"
        "  --rtol-coarse R    of the local searches (1e-6)\n"
        "  --rtol R           of the polish and the written result (1e-8)\n"
        "                     (absolute tolerance: rtol / 100 each)\n"
        "  --step-tol X       convergence: Gauss-Newton step below X rad/s (1e-5 with\n"
        "                     gradient algorithms; 2e-3 for LN_*, whose comparisons of\n"
        "                     f cannot resolve less at this integration noise)\n"
        "  --maxeval N        simulations per local search at most (50; 200 for LN_*)\n"
        "  --threads N        threads for the grid and the local searches (2)\n\n"
        "exit status: 0 converged; 1 the search stopped early or a simulation failed\n"
        "(the best point is still written, labelled not converged); 2 bad input;\n"
        "3 interrupted by SIGINT/SIGTERM: the search stops at its next simulation and\n"
        "the best point so far is written, labelled interrupted (a second signal stops\n"
        "at once, writing nothing)\n");
}

static void *preload_plot(void *arg)
{
    (void)arg;
    so_plot_preload();
    return NULL;
}

static void progress_line(const char *line, void *user)
{
    (void)user;
    fprintf(stderr, "swingopt passive: %s\n", line);
}

int cmd_passive(int argc, char **argv)
{
    /* The search's own options are the library's keys (so_passive_option,
     * the same as a problem file's [passive] section); they are applied
     * once the model is loaded, in this order (free resets the weights). */
    static const char *const search_keys[] = {
        "free", "weights", "end-weight", "algorithm", "global", "bounds", "start", "grid",
        "starts", "max-starts", "rtol-grid", "rtol-coarse", "rtol", "step-tol", "maxeval", "threads",
        /* the knee ligament (so_ligament_option) */
        "ligament", "ligament-model", "ligament-k", "ligament-shape", "ligament-limit",
        "ligament-damping"};
    enum { NSEARCH = (int)(sizeof search_keys / sizeof *search_keys) };
    enum {
        O_SEARCH = 256, /* O_SEARCH + k: search_keys[k] */
        O_DATA = O_SEARCH + NSEARCH, O_MODEL, O_OUT, O_PLOT, O_SUMMARY, O_SIDE, O_MAP, O_QUIET
    };
    struct option opts[NSEARCH + 10] = {
        {"data", required_argument, 0, O_DATA},         {"model", required_argument, 0, O_MODEL},
        {"out", required_argument, 0, O_OUT},           {"plot", required_argument, 0, O_PLOT},
        {"summary", required_argument, 0, O_SUMMARY},   {"side", required_argument, 0, O_SIDE},
        {"map", required_argument, 0, O_MAP},           {"quiet", no_argument, 0, O_QUIET},
        {"help", no_argument, 0, 'h'}};
    for (int k = 0; k < NSEARCH; k++)
        opts[9 + k] = (struct option){search_keys[k], required_argument, 0, O_SEARCH + k};
    opts[9 + NSEARCH] = (struct option){0, 0, 0, 0};
    const char *data = NULL, *model = NULL, *out = "results/for_pass_swing.mot", *plot = NULL,
               *summary = NULL;
    const char *search_arg[NSEARCH] = {0};
    so_map_opts map = {0};
    int c, rc;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c >= O_SEARCH && c < O_SEARCH + NSEARCH) {
            search_arg[c - O_SEARCH] = optarg;
            continue;
        }
        switch (c) {
        case O_DATA: data = optarg; break;
        case O_MODEL: model = optarg; break;
        case O_OUT: out = optarg; break;
        case O_PLOT: plot = optarg; break;
        case O_SUMMARY: summary = optarg; break;
        case O_SIDE:
            if (strcmp(optarg, "r") && strcmp(optarg, "l"))
                return cli_usage(CMD, "--side must be r or l, not '%s'", optarg);
            map.side = optarg[0];
            break;
        case O_MAP: map.map = optarg; break;
        case O_QUIET: cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage(CMD, "unexpected argument '%s'", argv[optind]);

    if (plot && !strcmp(plot, "none")) plot = "";
    char plot_default[4200];
    if (!plot) {
        snprintf(plot_default, sizeof plot_default, "%s", out);
        char *dot = strrchr(plot_default, '.'), *slash = strrchr(plot_default, '/');
        if (dot && (!slash || dot > slash)) *dot = '\0';
        strncat(plot_default, ".png", sizeof plot_default - strlen(plot_default) - 1);
        plot = plot_default;
    }
    if (plot[0] && !so_plot_device_for(plot))
        return cli_usage(CMD, "--plot: '%s' has no supported extension (.png, .svg, .pdf or 'none')", plot);

    double wall0 = so_wall_seconds();
    so_model *m = NULL;
    so_traj *s = NULL;
    if ((rc = cli_load_model(CMD, model, &m))) return rc;
    so_error err = {0};
    so_passive_opts po;
    so_ligaments ligs;
    memset(&ligs, 0, sizeof ligs);
    if ((rc = so_passive_defaults(m, &po, &err))) {
        so_model_free(m);
        return cli_fail(CMD, &err);
    }
    so_ligament_spec lspec;
    memset(&lspec, 0, sizeof lspec);
    for (int k = 0; !rc && k < NSEARCH; k++) {
        if (!search_arg[k]) continue;
        if (so_ligament_is_key(search_keys[k]) ? so_ligament_option(&lspec, search_keys[k], search_arg[k], NULL, 0, &err)
                                               : so_passive_option(&po, m, search_keys[k], search_arg[k], NULL, 0, &err))
            rc = cli_option_error(CMD, &err);
    }
    if (!rc && so_ligament_build(m, &lspec, &ligs, NULL, &err)) rc = cli_option_error(CMD, &err);
    if (!rc && ligs.n) {
        if (!po.free[ligs.lig[0].dof])
            rc = cli_usage(CMD, "--ligament knee needs a free knee (--free includes knee)");
        po.extra = so_ligament_extra;
        po.extra_user = &ligs;
    }
    if (rc) {
        so_model_free(m);
        return rc;
    }
    const char *algname = nlopt_algorithm_to_string((nlopt_algorithm)po.algorithm);
    if ((rc = cli_load_swing(CMD, m, data, &map, &s))) {
        so_model_free(m);
        return rc;
    }
    if (!cli_quiet) {
        po.progress = progress_line;
    }

    so_passive_result res;
    /* SIGINT/SIGTERM: the search stops at its next simulation and the best
     * point so far is written, labelled interrupted (exit 3) */
    cli_interrupt_install(NULL);
    po.cancel = cli_cancelled;
    /* The plotter's start-up (~20 ms: the cairo driver, fonts) runs on the
     * side while the search runs. */
    pthread_t preload;
    int preloading = plot[0] && pthread_create(&preload, NULL, preload_plot, NULL) == 0;
    int prc = so_passive(m, s, &po, &res, &err);
    if (preloading) pthread_join(preload, NULL);
    if (prc == SO_EINPUT || (prc && !res.sim.traj.t)) {
        rc = cli_fail(CMD, &err);
        so_passive_result_free(&res);
        so_traj_delete(s);
        so_model_free(m);
        return rc;
    }
    so_error perr = err; /* why it did not converge, if it did not */
    so_error_clear(&err);
    const char *status = res.converged ? "converged" : res.interrupted ? "interrupted" : "not_converged";

    /* outputs */
    char name[256];
    so_path_stem(out, name, sizeof name);
    if (!res.converged)
        strncat(name, res.interrupted ? "_interrupted" : "_not_converged", sizeof name - strlen(name) - 1);
    so_motion *mo = so_traj_motion(m, &res.sim.traj, name, SO_TRAJ_ALL);
    so_motion *md = so_traj_motion(m, s, NULL, 0);
    rc = (mo && md) ? SO_OK : so_error_set(&err, SO_ENUMERIC, "out of memory");
    if (!rc) rc = so_motion_write_simm(out, mo, &err);
    if (!rc && plot[0]) {
        const so_motion *tabs[2] = {md, mo};
        const char *labels[2] = {"measured", res.converged     ? "passive"
                                             : res.interrupted ? "passive (interrupted, best so far)"
                                                               : "passive (not converged)"};
        char title[256];
        int ankle = so_model_dof(m, "ankle_angle");
        snprintf(title, sizeof title, "Passive swing%s%s vs measured", ankle >= 0 && po.free[ankle] ? ", free ankle," : "",
                 ligs.n ? ", knee ligament," : "");
        so_plot_opts popt = {0};
        popt.title = title;
        rc = so_plot_angles(plot, tabs, labels, 2, &popt, &err);
    }

    const int hka[3] = {so_model_dof(m, "hip_angle"), so_model_dof(m, "knee_angle"), so_model_dof(m, "ankle_angle")};
    double rms3[3], max3[3];
    for (int k = 0; k < 3; k++) {
        rms3[k] = hka[k] >= 0 ? res.rms[hka[k]] * DEG : NAN;
        max3[k] = hka[k] >= 0 ? res.max[hka[k]] * DEG : NAN;
    }
    double wall = so_wall_seconds() - wall0;
    if (!rc && summary) {
        so_summary *js = so_summary_create();
        if (!js) rc = so_error_set(&err, SO_ENUMERIC, "out of memory");
        else {
            so_summary_set_string(js, "status", status, &err);
            so_summary_set_string(js, "command", "passive", &err);
            so_summary_set_string(js, "data", s->source, &err);
            so_summary_set_string(js, "model", m->source, &err);
            char freenames[256] = "";
            for (int j = 0; j < res.nfree; j++) {
                char path[128];
                int i = res.free_dof[j];
                snprintf(path, sizeof path, "initial_velocity_deg_s.%s", m->dof_name[i]);
                so_summary_set_number(js, path, res.init_u[i] * DEG, &err);
                snprintf(path, sizeof path, "data_initial_velocity_deg_s.%s", m->dof_name[i]);
                so_summary_set_number(js, path, res.data_u[i] * DEG, &err);
                snprintf(path, sizeof path, "gradient.%s", m->dof_name[i]);
                so_summary_set_number(js, path, res.gradient[i], &err);
                if (j) strcat(freenames, ",");
                strncat(freenames, m->dof_name[i], sizeof freenames - strlen(freenames) - 1);
            }
            so_summary_set_string(js, "free", freenames, &err);
            so_summary_set_joints(js, "rms_error_deg", rms3, &err);
            so_summary_set_joints(js, "max_error_deg", max3, &err);
            so_summary_set_number(js, "objective", res.objective_rms * DEG, &err);
            so_summary_set_string(js, "objective_is",
                                  "sqrt of the weighted mean square joint-angle error plus end term, deg", &err);
            so_summary_set_number(js, "objective_mean_square_rad2", res.objective, &err);
            so_summary_set_int(js, "simulations", res.simulations, &err);
            so_summary_set_int(js, "simulations_by_stage.grid", res.sim_grid, &err);
            so_summary_set_int(js, "simulations_by_stage.local", res.sim_local, &err);
            so_summary_set_int(js, "simulations_by_stage.polish", res.sim_polish, &err);
            so_summary_set_int(js, "simulations_by_stage.with_sensitivities", res.sim_sens, &err);
            so_summary_set_int(js, "local_minima", res.local_minima, &err);
            so_summary_set_int(js, "local_searches", res.local_searches, &err);
            cJSON *arr = cJSON_AddArrayToObject(so_summary_root(js), "minima");
            for (int q = 0; arr && q < res.local_minima; q++) {
                cJSON *o = cJSON_CreateObject(), *iv = cJSON_AddObjectToObject(o, "initial_velocity_deg_s");
                for (int j = 0; j < res.nfree; j++) {
                    int i = res.free_dof[j];
                    cJSON_AddNumberToObject(iv, m->dof_name[i], res.minima[q].p[i] * DEG);
                }
                cJSON_AddNumberToObject(o, "objective", sqrt(res.minima[q].objective) * DEG);
                cJSON_AddNumberToObject(o, "starts", res.minima[q].starts);
                cJSON_AddItemToArray(arr, o);
            }
            so_summary_set_string(js, "search.global", po.global == SO_PASSIVE_GLOBAL_GRID ? "grid" : "none", &err);
            so_summary_set_int(js, "search.grid_points", res.grid_points, &err);
            so_summary_set_number(js, "search.bounds_deg_s.lower", po.lower[res.free_dof[0]] * DEG, &err);
            so_summary_set_number(js, "search.bounds_deg_s.upper", po.upper[res.free_dof[0]] * DEG, &err);
            so_summary_set_string(js, "search.algorithm", algname, &err);
            so_summary_set_string(js, "search.nlopt_result", res.nlopt_result_name, &err);
            so_summary_set_bool(js, "search.stopped_by_step_test", res.stopped_by_step, &err);
            so_summary_set_int(js, "search.quasi_newton_steps_after_nlopt", res.gn_steps, &err);
            so_summary_set_number(js, "search.gauss_newton_step_rad_s", res.newton_step, &err);
            so_summary_set_bool(js, "search.at_bound", res.at_bound, &err);
            so_summary_set_number(js, "search.rtol_grid", po.rtol_grid, &err);
            so_summary_set_number(js, "search.rtol_coarse", po.rtol_coarse, &err);
            so_summary_set_number(js, "search.rtol", po.rtol, &err);
            so_summary_set_number(js, "search.step_tol_rad_s", res.step_tol, &err);
            so_summary_set_number(js, "search.end_weight", po.end_weight, &err);
            if (res.note[0]) so_summary_set_string(js, "note", res.note, &err);
            if (ligs.n) {
                const so_ligament *l = &ligs.lig[0];
                so_summary_set_string(js, "ligament.joint", m->dof_name[l->dof], &err);
                so_summary_set_string(js, "ligament.model", lspec.model ? "riener" : "anderson", &err);
                so_summary_set_number(js, "ligament.k_Nm", l->k_upper, &err);
                so_summary_set_number(js, "ligament.shape_per_rad", l->s_upper, &err);
                so_summary_set_number(js, "ligament.limit_deg", l->upper * DEG, &err);
                so_summary_set_number(js, "ligament.damping_Nms_per_rad", l->damping, &err);
                double peak = 0;
                for (int k = 0; k < res.sim.traj.n; k++) {
                    double t = res.sim.traj.tau[(size_t)k * m->ndof + l->dof];
                    if (fabs(t) > fabs(peak)) peak = t;
                }
                so_summary_set_number(js, "ligament.peak_moment_Nm", peak, &err);
            } else {
                so_summary_set_null(js, "ligament", &err);
            }
            so_summary_set_string(js, "out", out, &err);
            if (plot[0]) so_summary_set_string(js, "plot", plot, &err);
            so_summary_set_number(js, "wall_seconds", wall, &err);
            if (!rc) rc = so_summary_write(js, summary, &err);
            so_summary_free(js);
        }
    }
    if (!rc && !cli_quiet) {
        printf("passive swing of %s: pelvis", s->source);
        for (int i = 0; i < m->ndof; i++)
            if (!po.free[i] && m->dof_kind[i] == SO_AXIS_ROT && strncmp(m->dof_name[i], "pelvis", 6))
                printf(", %s", m->dof_name[i]);
        printf(" follow the data; ");
        for (int j = 0; j < res.nfree; j++) printf("%s%s", j ? ", " : "", m->dof_name[res.free_dof[j]]);
        printf(" free with zero torque%s\n", ligs.n ? " plus the knee ligament moment" : "");
        if (ligs.n) {
            const so_ligament *l = &ligs.lig[0];
            printf("  knee ligament (%s): %.3g N m x exp(%.4g/rad x (knee_angle - %.2f deg)), damping %.3g N m s/rad\n",
                   lspec.model ? "riener" : "anderson", l->k_upper, l->s_upper, l->upper * DEG, l->damping);
        }
        printf("  %s: best initial velocities",
               res.converged ? "converged" : res.interrupted ? "INTERRUPTED" : "NOT CONVERGED");
        for (int j = 0; j < res.nfree; j++) {
            int i = res.free_dof[j];
            printf("%s %s %.3f deg/s", j ? "," : "", m->dof_name[i], res.init_u[i] * DEG);
        }
        printf("\n    (the data's initial velocities:");
        for (int j = 0; j < res.nfree; j++) {
            int i = res.free_dof[j];
            printf("%s %.3f deg/s", j ? "," : "", res.data_u[i] * DEG);
        }
        printf(")\n");
        printf("  joint-angle error of the passive swing against the data (%d samples):\n", res.sim.traj.n);
        printf("    %-12s %10s %10s\n", "", "RMS (deg)", "max (deg)");
        for (int k = 0; k < 3; k++)
            if (hka[k] >= 0)
                printf("    %-12s %10.3f %10.3f%s\n", m->dof_name[hka[k]], rms3[k], max3[k],
                       po.free[hka[k]] ? "" : "  (prescribed)");
        printf("  objective (weighted RMS angle error): %.4f deg\n", res.objective_rms * DEG);
        if (po.global == SO_PASSIVE_GLOBAL_GRID)
            printf("  search: %d-point grid over [%.0f, %.0f] deg/s, %d local search%s with %s -> %d distinct "
                   "local minim%s\n",
                   res.grid_points, po.lower[res.free_dof[0]] * DEG, po.upper[res.free_dof[0]] * DEG,
                   res.local_searches, res.local_searches == 1 ? "" : "es", algname, res.local_minima,
                   res.local_minima == 1 ? "um" : "a");
        else
            printf("  search: one local search with %s from the start point\n", algname);
        for (int q = 0; q < res.local_minima && res.local_minima > 1; q++) {
            printf("    minimum %d:", q + 1);
            for (int j = 0; j < res.nfree; j++)
                printf(" %s %.2f", m->dof_name[res.free_dof[j]], res.minima[q].p[res.free_dof[j]] * DEG);
            printf(" deg/s, objective %.4f deg (%d start%s)\n", sqrt(res.minima[q].objective) * DEG,
                   res.minima[q].starts, res.minima[q].starts == 1 ? "" : "s");
        }
        if (res.converged)
        {
            if (res.gn_steps)
                printf("  converged: Gauss-Newton step %.2g rad/s <= %.2g (NLopt %s, then %d quasi-Newton step%s)\n",
                       res.newton_step, res.step_tol, res.nlopt_result_name, res.gn_steps, res.gn_steps == 1 ? "" : "s");
            else
                printf("  converged: Gauss-Newton step %.2g rad/s <= %.2g (NLopt %s%s)\n", res.newton_step,
                       res.step_tol, res.nlopt_result_name,
                       res.stopped_by_step ? ", stopped by that step test" : "");
        }
        else
            printf("  %s: %s; the best point found is written\n",
                   res.interrupted ? "INTERRUPTED" : "NOT CONVERGED", res.note);
        printf("  %d simulations (%d grid, %d local, %d polish; %d with sensitivities), %.3f s\n", res.simulations,
               res.sim_grid, res.sim_local, res.sim_polish, res.sim_sens, wall);
        printf("wrote %s\n", out);
        if (plot[0]) printf("wrote %s\n", plot);
        if (summary) printf("wrote %s\n", summary);
    }
    if (rc) cli_fail(CMD, &err);
    else if (prc) {
        fprintf(stderr, "swingopt passive: %s\n", perr.msg);
        rc = prc;
    }
    so_motion_free(mo);
    so_motion_free(md);
    so_passive_result_free(&res);
    so_traj_delete(s);
    so_model_free(m);
    return rc;
}
