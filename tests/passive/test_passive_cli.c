/* swingopt passive from the command line: bad options exit 2 and write
 * nothing; the summary and the motion file agree with each other and with
 * the data; the knee ligament stops hyperextension; a search stopped early
 * is labelled and exits 1; on the real trial (if present) the grid stage
 * beats a local search started in a false local minimum. */
#include "swingopt/motion.h"
#include "swingopt/summary.h"
#include "swingopt/swing.h"
#include "../files.h"
#include "../tap.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEG (180.0 / M_PI)

static const char *exe;
static char tmp[256];

static int run(const char *cmd, const char *args)
{
    return run_in(tmp, "'%s' %s %s", exe, cmd, args);
}

static double num(const so_summary *s, const char *path)
{
    double x = NAN;
    so_summary_get_number(s, path, &x);
    return x;
}

static void test_bad_options(void)
{
    static const char *const bad[] = {
        "--algorithm LD_NOPE",     "--algorithm GN_DIRECT",        "--free pelvis_tx",
        "--free elbow",            "--bounds 5,1",                 "--bounds 5",
        "--grid 1",                "--ligament hip",               "--ligament-k 3",
        "--rtol 0",                "--weights hip=-1",             "--weights hip",
        "--global mlsl",           "--threads 0",                  "--plot x.gif",
        "--data /nonexistent.mot", "--model /nonexistent.sd",      "--frobnicate",
        "--ligament knee --ligament-damping -1",                   "--free hip --ligament knee",
        "--end-weight -2",         "stray",
    };
    char out[512], args[1024];
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(out, sizeof out, "%s/bad%zu.mot", tmp, k);
        snprintf(args, sizeof args, "%s --out '%s' --summary '%s/bad.json' --quiet", bad[k], out, tmp);
        int rc = run("passive", args);
        char sumpath[512];
        snprintf(sumpath, sizeof sumpath, "%s/bad.json", tmp);
        char err[512] = "";
        FILE *fp = fopen(strcat(strcpy(err, tmp), "/stderr"), "r");
        char msg[512] = "";
        if (fp) {
            if (!fgets(msg, sizeof msg, fp)) msg[0] = '\0';
            fclose(fp);
        }
        msg[strcspn(msg, "\n")] = '\0';
        tap_ok(rc == 2 && !file_exists(out) && !file_exists(sumpath), "'%s' exits 2 (got %d), writes nothing: %s", bad[k], rc,
               msg);
    }
    tap_ok(run("passive", "--help") == 0 && file_has(strcat(strcpy(out, tmp), "/stdout"), "--ligament knee"),
           "--help exits 0 and documents --ligament");
}

/* RMS and max of (file - data) for hip and knee, deg */
static void errors_of(const so_motion *mo, const so_traj *s, const so_model *m, double *rms, double *mx)
{
    const char *nm[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    for (int j = 0; j < 3; j++) {
        int c = so_motion_column(mo, nm[j]), i = so_model_dof(m, nm[j]);
        double ss = 0, e = 0;
        for (int r = 0; r < mo->nrow; r++) {
            double q[SO_MAX_DOF];
            so_swing_eval(s, so_motion_get(mo, r, 0), q, NULL, NULL);
            double d = fabs(so_motion_get(mo, r, c) - q[i] * DEG);
            ss += d * d;
            e = fmax(e, d);
        }
        rms[j] = sqrt(ss / mo->nrow);
        mx[j] = e;
    }
}

static void test_default_run(void)
{
    char args[2048], mot[512], js[512], fig[512];
    snprintf(mot, sizeof mot, "%s/for_pass_swing.mot", tmp);
    snprintf(js, sizeof js, "%s/passive.json", tmp);
    snprintf(fig, sizeof fig, "%s/for_pass_swing.svg", tmp);
    snprintf(args, sizeof args, "--out '%s' --summary '%s'", mot, js);
    int rc = run("passive", args);
    char so[512];
    snprintf(so, sizeof so, "%s/stdout", tmp);
    tap_ok(rc == 0 && file_exists(mot) && file_exists(fig) && file_exists(js),
           "default run exits 0 (got %d), writes the motion, the plot beside it and the summary", rc);
    tap_ok(file_has(so, "converged: best initial velocities") && file_has(so, "distinct local minim"),
           "stdout reports the velocities and the number of local minima in words");
    so_summary *s = NULL;
    so_error err = {0};
    if (!tap_ok(so_summary_read(js, &s, &err) == 0, "summary parses (%s)", err.msg)) return;
    const char *keys[] = {"initial_velocity_deg_s.hip_angle", "initial_velocity_deg_s.knee_angle",
                          "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
                          "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
                          "objective", "simulations", "local_minima", "wall_seconds"};
    int all = 1;
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        if (!isfinite(num(s, keys[k]))) {
            all = 0;
            tap_ok(0, "summary key %s", keys[k]);
        }
    const char *st = so_summary_get_string(s, "status");
    tap_ok(all && st && !strcmp(st, "converged"), "summary has every required key, status \"%s\"", st ? st : "?");
    /* the file's row 0 speeds are the reported initial velocities */
    so_motion *mo = NULL;
    so_model *m = so_model_default(&err);
    so_traj *data = NULL;
    so_swing_default(m, &data, &err);
    if (!tap_ok(so_motion_read(mot, NULL, &mo, &err) == 0, "motion file reads back (%s)", err.msg)) return;
    double hv = so_motion_get(mo, 0, so_motion_column(mo, "hip_angle_vel"));
    double kv = so_motion_get(mo, 0, so_motion_column(mo, "knee_angle_vel"));
    TAP_NEAR(hv, num(s, "initial_velocity_deg_s.hip_angle"), 1e-6, "hip_angle_vel at t0 in the file = summary (deg/s)");
    TAP_NEAR(kv, num(s, "initial_velocity_deg_s.knee_angle"), 1e-6,
             "knee_angle_vel at t0 in the file = summary (deg/s)");
    double rms[3], mx[3];
    errors_of(mo, data, m, rms, mx);
    TAP_NEAR(rms[0], num(s, "rms_error_deg.hip_angle"), 1e-6, "hip RMS error recomputed from the file (deg)");
    TAP_NEAR(mx[1], num(s, "max_error_deg.knee_angle"), 1e-6, "knee max error recomputed from the file (deg)");
    TAP_NEAR(mx[2], 0.0, 1e-6, "ankle follows the data (prescribed): max error (deg)");
    double obj = sqrt(0.5 * (rms[0] * rms[0] + rms[1] * rms[1]));
    TAP_NEAR(num(s, "objective"), obj, 1e-6, "objective = RMS of hip and knee errors (deg)");
    /* without a ligament, the passive knee of this swing hyperextends */
    int kc = so_motion_column(mo, "knee_angle");
    double kmax = -1e9;
    for (int r = 0; r < mo->nrow; r++) kmax = fmax(kmax, so_motion_get(mo, r, kc));
    tap_ok(kmax > 7.45, "without a ligament the passive knee reaches %.1f deg of hyperextension (> 7.45)", kmax);
    so_motion_free(mo);
    so_summary_free(s);

    /* with the knee ligament (Anderson-Pandy constants, ligament.h) */
    snprintf(args, sizeof args, "--ligament knee --out '%s' --summary '%s' --plot none --quiet", mot, js);
    rc = run("passive", args);
    tap_ok(rc == 0, "--ligament knee exits 0 (got %d)", rc);
    if (so_motion_read(mot, NULL, &mo, &err) == 0) {
        kc = so_motion_column(mo, "knee_angle");
        int tc = so_motion_column(mo, "knee_angle_torque"), vc = so_motion_column(mo, "knee_angle_vel");
        double km = -1e9, tmin = 0, worst = 0;
        for (int r = 0; r < mo->nrow; r++) {
            double q = so_motion_get(mo, r, kc) / DEG, u = so_motion_get(mo, r, vc) / DEG;
            double tau = so_motion_get(mo, r, tc);
            double want = -6.09 * exp(33.94 * (q - 0.13)) + 11.03 * exp(-11.33 * (q + 2.4)) - 0.1 * u;
            worst = fmax(worst, fabs(tau - want) / (1.0 + fabs(want)));
            km = fmax(km, q * DEG);
            tmin = fmin(tmin, tau);
        }
        tap_ok(tc > 0 && worst < 1e-7,
               "knee_angle_torque in the file is the ligament moment -6.09 exp(33.94 (q - 0.13)) + 11.03 "
               "exp(-11.33 (q + 2.4)) - 0.1 u at every row (worst relative difference %.2g; most flexing %.1f N m)",
               worst, tmin);
        tap_ok(km < kmax - 10.0, "the ligament stops the hyperextension: max knee angle %.2f deg (%.1f without)", km,
               kmax);
        so_motion_free(mo);
    }
    if (so_summary_read(js, &s, &err) == 0) {
        tap_ok(num(s, "ligament.k_Nm") == 6.09 && num(s, "ligament.damping_Nms_per_rad") == 0.1,
               "summary records the ligament constants");
        so_summary_free(s);
    }
    /* free ankle */
    snprintf(args, sizeof args, "--free hip,knee,ankle --out '%s' --summary '%s' --plot none --quiet", mot, js);
    rc = run("passive", args);
    if (tap_ok(rc == 0 && so_summary_read(js, &s, &err) == 0, "--free hip,knee,ankle exits 0 (got %d)", rc)) {
        tap_ok(isfinite(num(s, "initial_velocity_deg_s.ankle_angle")) && num(s, "rms_error_deg.ankle_angle") > 0,
               "free ankle: its initial velocity %.1f deg/s is searched, its error %.2f deg RMS",
               num(s, "initial_velocity_deg_s.ankle_angle"), num(s, "rms_error_deg.ankle_angle"));
        so_summary_free(s);
    }
    /* a search stopped early: labelled, exit 1, best point still written */
    snprintf(args, sizeof args, "--global none --maxeval 2 --out '%s' --summary '%s' --plot none", mot, js);
    rc = run("passive", args);
    tap_ok(rc == 1 && file_has(mot, "not_converged") && file_has(so, "NOT CONVERGED"),
           "--maxeval 2 exits 1 (got %d); file and stdout say not converged", rc);
    if (so_summary_read(js, &s, &err) == 0) {
        const char *st2 = so_summary_get_string(s, "status");
        const char *nr = so_summary_get_string(s, "search.nlopt_result");
        tap_ok(st2 && !strcmp(st2, "not_converged") && nr && !strcmp(nr, "MAXEVAL_REACHED"),
               "summary status %s with NLopt result %s", st2 ? st2 : "?", nr ? nr : "?");
        so_summary_free(s);
    }
    so_traj_delete(data);
    so_model_free(m);
}

static void test_real_trial(void)
{
    const char *shared = tap_env("SWINGOPT_SHARED_DATA", NULL);
    char ik[1024], grf[1024];
    snprintf(ik, sizeof ik, "%s/opensim-gait10dof/subject01_walk_IK.mot", shared ? shared : "");
    snprintf(grf, sizeof grf, "%s/opensim-gait10dof/subject01_walk_grf.mot", shared ? shared : "");
    if (!shared || !file_exists(ik) || !file_exists(grf)) {
        tap_skip("real trial: data/opensim-gait10dof not found (SWINGOPT_SHARED_DATA)");
        return;
    }
    char args[4096], swing[512], mot[512], js[512];
    snprintf(swing, sizeof swing, "%s/real_swing.mot", tmp);
    snprintf(mot, sizeof mot, "%s/real_pass.mot", tmp);
    snprintf(js, sizeof js, "%s/real.json", tmp);
    snprintf(args, sizeof args, "--kinematics '%s' --grf '%s' --out '%s' --quiet", ik, grf, swing);
    if (!tap_ok(run("prepare", args) == 0, "prepare the real trial's first right swing")) return;
    /* hip, knee, ankle free with the knee ligament: a genuine local minimum
     * near (-40, 476, 110) deg/s; a local search started there stays there,
     * the grid stage finds the lower one */
    snprintf(args, sizeof args,
             "--data '%s' --free hip,knee,ankle --ligament knee --global none --start hip=-40,knee=476,ankle=110 "
             "--out '%s' --summary '%s' --plot none --quiet", swing, mot, js);
    int rc = run("passive", args);
    so_summary *s = NULL;
    so_error err = {0};
    double local = NAN, global = NAN;
    if (rc == 0 && so_summary_read(js, &s, &err) == 0) {
        local = num(s, "objective");
        so_summary_free(s);
    }
    snprintf(args, sizeof args, "--data '%s' --free hip,knee,ankle --ligament knee --out '%s' --summary '%s' "
             "--plot none --quiet", swing, mot, js);
    int rc2 = run("passive", args);
    int nmin = 0;
    if (rc2 == 0 && so_summary_read(js, &s, &err) == 0) {
        global = num(s, "objective");
        nmin = (int)num(s, "local_minima");
        so_summary_free(s);
    }
    tap_ok(rc == 0 && rc2 == 0 && global < local - 1.0,
           "real trial, free ankle + ligament: the local search from (-40, 476, 110) deg/s converges to %.3f deg; "
           "the grid stage finds %.3f deg (lower by > 1 deg), %d distinct local minima", local, global, nmin);
}

int main(void)
{
    exe = tap_env("SWINGOPT_EXE", NULL);
    if (!exe) {
        tap_skip("SWINGOPT_EXE not set (run through meson test)");
        return tap_done();
    }
    snprintf(tmp, sizeof tmp, "/tmp/swingopt-passive-XXXXXX");
    if (!mkdtemp(tmp)) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    test_bad_options();
    test_default_run();
    test_real_trial();
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd)) {}
    return tap_done();
}
