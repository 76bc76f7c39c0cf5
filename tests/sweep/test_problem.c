/* Problem files, model variations, sweep values and the heat map. */
#include "tap.h"
#include "report/report_util.h"
#include "swingopt/dynamics.h"
#include "swingopt/plot_heatmap.h"
#include "swingopt/problem.h"
#include "swingopt/simulate.h"
#include "swingopt/sweep.h"
#include "swingopt/swing.h"
#include "swingopt/task.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[256];

static const char *write_file(const char *name, const char *text)
{
    static char path[8][512];
    static int k = 0;
    char *p = path[k++ % 8];
    snprintf(p, 512, "%s/%s", dir, name);
    FILE *fp = fopen(p, "w");
    fputs(text, fp);
    fclose(fp);
    return p;
}

/* max |a - b| / max(1, |b|) of inverse dynamics and mass matrices at
 * random states */
static double dynamics_diff(const so_model *a, const so_model *b)
{
    so_data *da = so_data_create(a), *db = so_data_create(b);
    const int n = a->ndof;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], ud[SO_MAX_DOF], ta[SO_MAX_DOF], tb[SO_MAX_DOF];
    double Ma[SO_MAX_DOF * SO_MAX_DOF], Mb[SO_MAX_DOF * SO_MAX_DOF], worst = 0;
    unsigned s = 12345;
    for (int trial = 0; trial < 8; trial++) {
        for (int i = 0; i < n; i++) {
            s = s * 1103515245u + 12345u;
            q[i] = ((s >> 8) % 2000) / 1000.0 - 1.0;
            s = s * 1103515245u + 12345u;
            u[i] = ((s >> 8) % 2000) / 500.0 - 2.0;
            s = s * 1103515245u + 12345u;
            ud[i] = ((s >> 8) % 2000) / 100.0 - 10.0;
        }
        so_inverse(a, da, q, u, ud, ta);
        so_inverse(b, db, q, u, ud, tb);
        so_mass_matrix(a, da, q, Ma);
        so_mass_matrix(b, db, q, Mb);
        for (int i = 0; i < n; i++) worst = fmax(worst, fabs(ta[i] - tb[i]) / fmax(1, fabs(tb[i])));
        for (int i = 0; i < n * n; i++) worst = fmax(worst, fabs(Ma[i] - Mb[i]) / fmax(1, fabs(Mb[i])));
    }
    so_data_free(da);
    so_data_free(db);
    return worst;
}

static void test_model_change(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    int femur = so_model_body(m, "femur"), calcn = so_model_body(m, "calcn");
    /* A point mass off the femur's COM, against the same mass as a separate
     * body welded there (the parser and the builder's weld path, an
     * independent composition of inertias).  The weld body needs a positive
     * definite inertia: 1e-12 kg m^2, far below the tolerance. */
    const double dm = 0.7, p[3] = {0.02, -0.05, 0.01};
    so_body_change ch = {femur, SO_CHANGE_ADDED_MASS, dm, {p[0], p[1], p[2]}};
    so_model *a = so_model_change(m, &ch, 1, &err);
    tap_ok(a != NULL, "added-mass-at on the femur builds (%s)", a ? "" : err.msg);
    const char *base = so_model_default_text();
    size_t n = strlen(base) + 1024;
    char *text = malloc(n);
    snprintf(text, n,
             "%s\nbody = weight inb = femur joint = weld\nmass = %.17g\n"
             "inertia = 1e-12 0 0\n 0 1e-12 0\n 0 0 1e-12\n"
             "bodytojoint = 0 0 0\ninbtojoint = %.17g %.17g %.17g\n",
             base, dm, p[0], p[1], p[2]);
    so_model *b = so_model_parse(text, "welded.sd", &err);
    free(text);
    tap_ok(b != NULL, "the welded-weight model parses (%s)", b ? "" : err.msg);
    if (a && b) {
        double d = dynamics_diff(a, b);
        tap_ok(d < 1e-9, "point mass by so_model_change = welded body: inverse dynamics and mass "
               "matrix agree to %.2g (relative, tol 1e-9)", d);
        TAP_NEAR(a->total_mass, m->total_mass + dm, 1e-12, "total mass grows by the added mass");
        /* the joint to the tibia must not move in space */
        so_data *da = so_data_create(a), *d0 = so_data_create(m);
        double q[SO_MAX_DOF] = {0.1, 0.9, 0.2, 0.5, -0.8, 0.1}, ja[3], j0[3];
        int tib = so_model_body(m, "tibia");
        so_joint_centre(a, da, q, tib, ja);
        so_joint_centre(m, d0, q, tib, j0);
        double dj = fabs(ja[0] - j0[0]) + fabs(ja[1] - j0[1]) + fabs(ja[2] - j0[2]);
        tap_ok(dj < 1e-14, "the knee stays where it was (moved %.2g m)", dj);
        so_data_free(da);
        so_data_free(d0);
    }
    so_model_free(a);
    so_model_free(b);
    /* at the COM: COM and inertia unchanged, the foot just heavier */
    so_body_change c2 = {calcn, SO_CHANGE_ADDED_MASS, 1.5, {0, 0, 0}};
    a = so_model_change(m, &c2, 1, &err);
    TAP_NEAR(a->body[calcn].mass, m->body[calcn].mass + 1.5, 1e-12, "added-mass at the COM: foot mass");
    TAP_NEAR(a->body[calcn].inertia[8], m->body[calcn].inertia[8], 0, "added-mass at the COM: Izz unchanged");
    so_model_free(a);
    /* mass-scale: the body's inertia scales with it, so gravity-free
     * dynamics of that body alone scale exactly: compare with a model whose
     * every body is scaled (tau scales by s everywhere) */
    so_body_change all[4];
    for (int k = 0; k < m->nbody; k++) all[k] = (so_body_change){k, SO_CHANGE_MASS_SCALE, 1.3, {0, 0, 0}};
    a = so_model_change(m, all, m->nbody, &err);
    {
        so_data *da = so_data_create(a), *d0 = so_data_create(m);
        double q[SO_MAX_DOF] = {0.1, 0.9, 0.2, 0.5, -0.8, 0.1}, u[SO_MAX_DOF] = {0.3, -0.2, 1, 2, -3, 1};
        double ud[SO_MAX_DOF] = {1, 2, 3, -4, 5, -6}, ta[SO_MAX_DOF], t0[SO_MAX_DOF], worst = 0;
        so_inverse(a, da, q, u, ud, ta);
        so_inverse(m, d0, q, u, ud, t0);
        for (int i = 0; i < m->ndof; i++) worst = fmax(worst, fabs(ta[i] - 1.3 * t0[i]));
        tap_ok(worst < 1e-11, "mass-scale 1.3 on every body scales every torque by 1.3 (max dev %.2g)", worst);
        so_data_free(da);
        so_data_free(d0);
    }
    so_model_free(a);
    so_body_change bad = {femur, SO_CHANGE_IZZ, -1, {0, 0, 0}};
    so_error e2 = {0};
    a = so_model_change(m, &bad, 1, &e2);
    tap_ok(!a && e2.code == SO_EINPUT && strstr(e2.msg, "femur"), "izz = -1: refused naming the body (%s)", e2.msg);
    so_body_change bad2 = {femur, SO_CHANGE_INERTIA_SCALE, 0.0, {0, 0, 0}};
    a = so_model_change(m, &bad2, 1, &e2);
    tap_ok(!a && e2.code == SO_EINPUT, "inertia-scale = 0: refused");
    so_model_free(m);
}

static void test_problem_errors(void)
{
    so_problem *p = NULL;
    so_error err = {0};
    const char *f = write_file("bad_key.ini", "[problem]\ntask = forward\n\n[forward]\nrtol = 1e-6\nfrobnicate = 3\n");
    int rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "bad_key.ini:6:") && strstr(err.msg, "frobnicate"),
           "unknown key: SO_EINPUT naming file:line and the key (%s)", err.msg);
    f = write_file("bad_value.ini", "[problem]\ntask = forward\n[forward]\n\nrtol = fast\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "bad_value.ini:5:"), "bad number names its line (%s)", err.msg);
    f = write_file("bad_dof.ini", "[problem]\ntask = forward\n[forward]\npassive = hip,shoulder\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, ":4:") && strstr(err.msg, "shoulder"),
           "unknown coordinate names its line (%s)", err.msg);
    f = write_file("bad_body.ini", "[problem]\ntask = inverse\n[model]\nshin.added-mass = 1\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, ":4:") && strstr(err.msg, "shin"),
           "unknown body names its line (%s)", err.msg);
    f = write_file("twice.ini", "[problem]\ntask = inverse\ntask = forward\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, ":3:"), "a key given twice is an error (%s)", err.msg);
    f = write_file("ref.ini", "[problem]\ntask = forward\n[forward]\nrtol = ${tol}\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, ":4:") && strstr(err.msg, "tol"),
           "a ${reference} outside a sweep is an error (%s)", err.msg);
    f = write_file("notask.ini", "[problem]\nmodel = builtin\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "task"), "no task: error (%s)", err.msg);
    f = write_file("both.ini", "[problem]\ntask = inverse\nmodel = x.sd\n[model]\nmass = 80\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT, "model file and scaled subject together: error (%s)", err.msg);

    /* polish13: the command line's outputs are planned before the model is
     * parsed; a second --set of one entry is refused */
    char broken[512];
    snprintf(broken, sizeof broken, "%s", write_file("broken.sd", "garbage line\n"));
    f = write_file("broken_model.ini", "[problem]\ntask = inverse\nmodel = broken.sd\n");
    rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "broken.sd:1:") && !p,
           "a broken model without outputs: its parse error (%s)", err.msg);
    const char *outs[3] = {NULL, NULL, NULL};
    for (int k = 0; k < 3; k++) {
        outs[k] = broken;
        so_error_clear(&err);
        rc = so_problem_read_outputs(f, NULL, 0, outs, &p, &err);
        char want[600];
        snprintf(want, sizeof want, "--%s %s is the same file as model", k == 0 ? "out" : k == 1 ? "summary" : "plot", broken);
        tap_ok(rc == SO_EINPUT && strstr(err.msg, want) && !p,
               "output %d of the command line names the broken model: the clash, not the parse error (%s)", k, err.msg);
        outs[k] = NULL;
    }
    const char *twice[2] = {"inverse.out=a.mot", "inverse.out=b.mot"};
    f = write_file("set_twice.ini", "[problem]\ntask = inverse\n");
    rc = so_problem_read(f, twice, 2, &p, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "--set inverse.out given twice ('a.mot' and 'b.mot')") && !p,
           "--set of one entry twice: refused, naming both values (%s)", err.msg);
}

/* The forward task maps its keys onto so_sim_opts exactly as the command
 * line does: same metrics as a direct library call. */
static void test_forward_matches_library(void)
{
    const char *f = write_file("fwd.ini",
                               "[problem]\ntask = forward\n[forward]\ntorques = consistent\n"
                               "prescribe = pelvis_tx, pelvis_ty,pelvis_rotation,ankle\n"
                               "passive = hip,knee\ninit-vel = hip=150, knee=-300 ; deg/s\n"
                               "rtol = 1e-7\natol = 1e-9\n");
    so_problem *p = NULL;
    so_error err = {0};
    int rc = so_problem_read(f, NULL, 0, &p, &err);
    tap_ok(rc == SO_OK, "forward problem reads (%s)", err.msg);
    if (rc) return;
    so_run_result r;
    rc = so_problem_run(p, 0, &r, &err);
    const so_model *m = so_problem_model(p);
    so_sim_opts o;
    so_sim_defaults(&o);
    const char *pres[4] = {"pelvis_tx", "pelvis_ty", "pelvis_rotation", "ankle_angle"};
    for (int k = 0; k < 4; k++) o.prescribed[so_model_dof(m, pres[k])] = 1;
    int hip = so_model_dof(m, "hip_angle"), knee = so_model_dof(m, "knee_angle");
    o.passive[hip] = o.passive[knee] = 1;
    o.init_u_set[hip] = o.init_u_set[knee] = 1;
    o.init_u[hip] = 150 * M_PI / 180;
    o.init_u[knee] = -300 * M_PI / 180;
    o.rtol = 1e-7;
    o.atol = 1e-9;
    o.drive = SO_DRIVE_CONSISTENT;
    so_sim_result res;
    so_simulate(m, so_problem_swing(p), &o, &res, &err);
    double rms[SO_MAX_DOF], mx[SO_MAX_DOF];
    so_sim_error(m, so_problem_swing(p), &res, rms, mx);
    double e = sqrt(0.5 * (rms[hip] * rms[hip] + rms[knee] * rms[knee])) * 180 / M_PI;
    const char *const *mn;
    so_task_metrics_names(SO_TASK_FORWARD, &mn);
    tap_ok(rc == SO_OK && !strcmp(mn[0], "error_rms_deg") && r.metric[0] == e,
           "forward task = so_simulate with the same options: error_rms_deg %.12g = %.12g", r.metric[0], e);
    tap_ok(r.metric[1] == rms[hip] * 180 / M_PI && r.metric[7] == (double)res.steps,
           "hip RMS error and step count identical too");
    so_sim_result_free(&res);
    so_run_result_free(&r);
    /* an override acts like editing the file */
    so_problem_free(p);
    const char *ov[1] = {"forward.init-vel=hip=100,knee=-300"};
    rc = so_problem_read(f, ov, 1, &p, &err);
    so_run_result r2;
    so_problem_run(p, 0, &r2, &err);
    tap_ok(rc == SO_OK && fabs(r2.metric[0] - e) > 0.1, "--set forward.init-vel changes the run (%.4g vs %.4g deg)",
           r2.metric[0], e);
    so_run_result_free(&r2);
    so_problem_free(p);
}

/* Every option marked as a command-line flag is one: swingopt TASK --help
 * lists --KEY. */
static void test_flags_exist(void)
{
    const char *exe = getenv("SWINGOPT_EXE");
    if (!exe) { tap_skip("SWINGOPT_EXE not set"); return; }
    for (int t = 0; t < SO_TASK_COUNT; t++) {
        char cmd[4200];
        snprintf(cmd, sizeof cmd, "'%s' %s --help 2>&1", exe, so_task_name((so_task)t));
        FILE *fp = popen(cmd, "r");
        static char help[65536];
        size_t n = fp ? fread(help, 1, sizeof help - 1, fp) : 0;
        help[n] = '\0';
        if (fp) pclose(fp);
        const so_task_option *o;
        int no = so_task_options((so_task)t, &o), missing = 0, ncli = 0;
        char which[512] = "";
        for (int i = 0; i < no; i++) {
            if (!(o[i].where & SO_OPT_CLI)) continue;
            ncli++;
            char flag[160];
            snprintf(flag, sizeof flag, "--%s", o[i].key);
            /* the flag followed by a non-name character */
            const char *at = help;
            int found = 0;
            while ((at = strstr(at, flag))) {
                char c = at[strlen(flag)];
                if (!(c == '-' || (c >= 'a' && c <= 'z'))) { found = 1; break; }
                at++;
            }
            if (!found) {
                /* not in the help text: is it at least accepted?  An empty
                 * value gives a parse error for an accepted numeric flag,
                 * "unknown or incomplete option" for an unknown one */
                char cmd2[4400], out[4096];
                snprintf(cmd2, sizeof cmd2, "cd '%s' && '%s' %s %s= 2>&1", dir, exe, so_task_name((so_task)t), flag);
                FILE *q = popen(cmd2, "r");
                size_t m = q ? fread(out, 1, sizeof out - 1, q) : 0;
                out[m] = '\0';
                if (q) pclose(q);
                if (strstr(out, "unknown or incomplete option") || !m) {
                    missing++;
                    strncat(which, flag, sizeof which - strlen(which) - 2);
                    strcat(which, " ");
                } else {
                    printf("# %s is accepted by swingopt %s but not listed in its --help\n", flag,
                           so_task_name((so_task)t));
                }
            }
        }
        tap_ok(missing == 0 && ncli > 0, "[%s]: the %d keys marked as flags are flags of swingopt %s%s%s",
               so_task_name((so_task)t), ncli, so_task_name((so_task)t), missing ? "; missing: " : "", which);
    }
}

static void test_sweep_values(void)
{
    const char *f = write_file("values.ini",
                               "[sweep]\na = linspace 0 1 5\nb = range -0.3 0.3 0.1\nc = logspace 1 1000 4\n"
                               "[problem]\ntask = forward\n[forward]\n"
                               "init-vel = hip=${a},knee=${b}\nrtol = ${c}e-9\n");
    so_sweep *s = NULL;
    so_error err = {0};
    int rc = so_sweep_read(f, &s, &err);
    tap_ok(rc == SO_OK, "sweep file with three parameters reads (%s)", err.msg);
    if (rc) return;
    tap_ok(so_sweep_points(s) == 5 * 7 * 4, "grid: 5 x 7 x 4 = %d points", so_sweep_points(s));
    const char *v[3];
    so_sweep_point(s, 0, v);
    int ok0 = !strcmp(v[0], "0") && !strcmp(v[1], "-0.3") && !strcmp(v[2], "1");
    so_sweep_point(s, 3 * 28 + 3 * 4 + 2, v);
    int ok1 = !strcmp(v[0], "0.75") && !strcmp(v[1], "0") && !strcmp(v[2], "100");
    so_sweep_point(s, 139, v);
    int ok2 = !strcmp(v[0], "1") && !strcmp(v[1], "0.3") && !strcmp(v[2], "1000");
    tap_ok(ok0 && ok1 && ok2,
           "values: first slowest; linspace 0.75, range 0 (not 5.5e-17), logspace 100, ends exact "
           "(last point %s, %s, %s)", v[0], v[1], v[2]);
    so_sweep_free(s);
    f = write_file("unused.ini", "[sweep]\na = 1, 2\nb = 3, 4\n[problem]\ntask = forward\n[forward]\n"
                                 "init-vel = hip=${a}\n");
    rc = so_sweep_read(f, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "unused.ini:3:") && strstr(err.msg, "'b'"),
           "an unused parameter is an error at its line (%s)", err.msg);
    f = write_file("badpoint.ini", "[sweep]\ntol = 1e-6, 2, 1e-8\n[problem]\ntask = forward\n[forward]\n"
                                   "rtol = ${tol}\n");
    rc = so_sweep_read(f, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, ":6:") && strstr(err.msg, "point 1"),
           "a bad value at one point is caught before running, naming line and point (%s)", err.msg);
    f = write_file("zip.ini", "[sweep]\ncombine = zip\na = 1, 2, 3\nb = 4, 5\n[problem]\ntask = forward\n"
                              "[forward]\ninit-vel = hip=${a},knee=${b}\n");
    rc = so_sweep_read(f, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "zip"), "zip of unequal lists: error (%s)", err.msg);
}

static void test_heatmap(void)
{
    /* 3 x 2 grid: lowest value at the left of the top row, highest at the
     * right of the bottom row, one missing cell */
    double x[3] = {0, 1, 3}, y[2] = {10, 20};
    double z[6] = {5, 7, 9, /* y = 10 */ 1, NAN, 6 /* y = 20 */};
    so_heatmap h = {0};
    h.nx = 3;
    h.ny = 2;
    h.x = x;
    h.y = y;
    h.z = z;
    h.xlabel = "x";
    h.ylabel = "y";
    h.zlabel = "z";
    h.title = "test";
    char path[600];
    snprintf(path, sizeof path, "%s/heat.png", dir);
    so_error err = {0};
    int rc = so_plot_heatmap(path, &h, NULL, &err);
    unsigned w = 0, hh = 0;
    int is_png = png_header(path, &w, &hh);
    tap_ok(rc == SO_OK && is_png && w == 1000 && hh == 850, "heat map PNG written (%ux%u) %s", w, hh, err.msg);
#ifdef HAVE_LIBPNG
    rgb_image img;
    if (png_load(path, &img)) {
        int lo[3], hi[3];
        so_heatmap_colour(0, lo);
        so_heatmap_colour(1, hi);
        colour_stats a = colour_scan(&img, lo[0], lo[1], lo[2], 3);
        colour_stats b = colour_scan(&img, hi[0], hi[1], hi[2], 3);
        colour_stats g = colour_scan(&img, 200, 200, 200, 2);
        /* the low cell (x = 0, y = 20) is up-left of the high one (x = 3, y = 10) */
        tap_ok(a.count > 2000 && b.count > 2000 && a.mx < b.mx && a.my < b.my,
               "lowest cell drawn up-left of the highest (%ld px at %.0f,%.0f; %ld px at %.0f,%.0f)",
               a.count, a.mx, a.my, b.count, b.mx, b.my);
        /* the missing cell (x = 1, y = 20) is grey, right of the low cell,
         * above the high one */
        tap_ok(g.count > 2000 && g.mx > a.mx && g.mx < b.mx && g.my < b.my,
               "missing cell grey, between them in x (%ld px at %.0f,%.0f)", g.count, g.mx, g.my);
        /* uneven grid: the x = 3 column reaches from 2 to 4, twice the width
         * of x = 0 (-0.5 to 0.5); the rows are equally high, so the pixel
         * counts have that ratio (less a few of the colour bar's) */
        double ratio = (double)b.count / (double)a.count;
        tap_ok(fabs(ratio - 2.0) < 0.1, "cells reach halfway to the neighbours (area ratio %.3f, want 2)",
               ratio);
        free(img.px);
    } else {
        tap_ok(0, "decode the heat map PNG");
    }
#else
    tap_skip("libpng not available: heat map pixels not checked");
#endif
    double xb[2] = {1, 1};
    h.nx = 2;
    h.ny = 1;
    h.x = xb;
    rc = so_plot_heatmap(path, &h, NULL, &err);
    tap_ok(rc == SO_EINPUT, "x not increasing: SO_EINPUT (%s)", err.msg);
    int c0[3], c1[3];
    so_heatmap_colour(0, c0);
    so_heatmap_colour(1, c1);
    tap_ok(c0[0] == 0x44 && c0[1] == 0x01 && c0[2] == 0x54 && c1[0] == 0xfd && c1[1] == 0xe7 && c1[2] == 0x25,
           "colour scale ends at viridis' #440154 and #fde725");
}

/* so_task_busy_threads: the passive search's grid and local searches keep
 * --threads threads busy (the command line then loads the plotter only
 * when the search goes on in one); every other task, and a passive search
 * on one thread or without its grid, one */
static void test_busy_threads(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        tap_ok(0, "built-in model and swing: %s", err.msg);
        so_model_free(m);
        return;
    }
    so_task_spec *p = so_task_create(SO_TASK_PASSIVE, m, s, &err);
    so_task_spec *f = so_task_create(SO_TASK_FORWARD, m, s, &err);
    tap_ok(p && f, "passive and forward specs: %s", err.msg);
    if (p && f) {
        int b_def = so_task_busy_threads(p);
        int b3 = !so_task_set(p, "threads", "3", NULL, 0, &err) ? so_task_busy_threads(p) : -1;
        int bnone = !so_task_set(p, "global", "none", NULL, 0, &err) ? so_task_busy_threads(p) : -1;
        int b1 = (!so_task_set(p, "global", "grid", NULL, 0, &err) && !so_task_set(p, "threads", "1", NULL, 0, &err))
                     ? so_task_busy_threads(p) : -1;
        tap_ok(b_def == 2 && b3 == 3 && bnone == 1 && b1 == 1 && so_task_busy_threads(f) == 1,
               "busy threads: passive %d (default), %d (threads 3), %d (global none), %d (threads 1); forward %d",
               b_def, b3, bnone, b1, so_task_busy_threads(f));
    }
    so_task_free(p);
    so_task_free(f);
    so_traj_delete(s);
    so_model_free(m);
}

int main(void)
{
    if (!scratch_dir(dir, sizeof dir, "problem")) {
        tap_ok(0, "scratch directory");
        return tap_done();
    }
    test_model_change();
    test_problem_errors();
    test_forward_matches_library();
    test_flags_exist();
    test_sweep_values();
    test_heatmap();
    test_busy_threads();
    scratch_remove(dir);
    return tap_done();
}
