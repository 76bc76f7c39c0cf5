/* Plots: valid PNG/SVG/PDF files of the requested size, lines where the
 * data says, no temporary files, errors without output, radians shown in
 * degrees, several threads at once. */
#include "../tap.h"
#include "report_util.h"

#include "swingopt/motion.h"
#include "swingopt/plot.h"

#include <pthread.h>

static const char *const inv_labels[] = {
    "time", "hip_angle", "knee_angle", "ankle_angle",
    "hip_angle_torque", "knee_angle_torque", "ankle_angle_torque",
};

/* A swing-like table: angles in degrees, torques in N m. */
static so_motion *make_table(const char *name, int nrow, double phase, int with_torques,
                             int in_degrees)
{
    const int ncol = with_torques ? 7 : 4;
    so_motion *mo = so_motion_create(nrow, ncol, inv_labels);
    if (!mo) return NULL;
    snprintf(mo->name, sizeof mo->name, "%s", name);
    mo->in_degrees = in_degrees;
    const double k = in_degrees ? 1.0 : M_PI / 180.0;
    for (int r = 0; r < nrow; r++) {
        const double t = 0.4 * r / (nrow - 1), w = 2 * M_PI * t / 0.4;
        so_motion_set(mo, r, 0, t);
        so_motion_set(mo, r, 1, k * (-10 + 35 * sin(0.5 * w + phase)));
        so_motion_set(mo, r, 2, k * (-60 * sin(0.5 * w + phase) * sin(0.5 * w)));
        so_motion_set(mo, r, 3, k * (5 * sin(w + phase)));
        if (with_torques) {
            so_motion_set(mo, r, 4, 30 * cos(w));
            so_motion_set(mo, r, 5, -12 * sin(w) * t / 0.4);
            so_motion_set(mo, r, 6, 2 * sin(w + 1));
        }
    }
    return mo;
}

typedef struct thread_job {
    char path[512];
    const so_motion *mo;
    int rc;
} thread_job;

static void *thread_plot(void *arg)
{
    thread_job *j = arg;
    so_error err = {0};
    j->rc = so_plot_torques(j->path, j->mo, NULL, &err);
    return NULL;
}

int main(void)
{
    char dir[256];
    if (!scratch_dir(dir, sizeof dir, "plot")) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    char path[512];
    so_error err = {0};
    unsigned w = 0, h = 0;

    /* issue 15 item 5: axis text.  Generalized forces in N and N m; the
     * panel scale against PLplot's own exponents: 10^e with e a multiple
     * of 3 bringing the largest value into [1, 1000), written into the
     * unit (U+2212 minus in the superscript). */
    {
        char lab[256];
        so_plot_force_label(lab, sizeof lab, "pelvis_rotation", 1);
        tap_ok(!strcmp(lab, "pelvis rotation moment (N m)"), "moment label '%s' in N m", lab);
        so_plot_force_label(lab, sizeof lab, "pelvis_tx", 0);
        tap_ok(!strcmp(lab, "pelvis tx force (N)"), "force label '%s' in N", lab);
        const struct { double amax; int e; } ex[] = {
            {0.0043, -3}, {0.099, -3}, {0.1, 0}, {57.8, 0}, {9999, 0}, {1e4, 3}, {2.5e5, 3}, {3e-7, -9}, {0, 0}};
        int bad = 0;
        for (size_t i = 0; i < sizeof ex / sizeof ex[0]; i++) {
            const int e = so_plot_y_exponent(ex[i].amax);
            const double scaled = ex[i].amax * pow(10.0, -e);
            if (e != ex[i].e || (ex[i].amax > 0 && !(scaled >= 0.1 && scaled < 1e4))) {
                bad++;
                printf("# amax %g: exponent %d, want %d\n", ex[i].amax, e, ex[i].e);
            }
        }
        tap_ok(!bad, "panel exponents: multiples of 3, scaled values plain");
        so_plot_scaled_label(lab, sizeof lab, "hip error (deg)", -3);
        tap_ok(!strcmp(lab, "hip error (10#u\xe2\x88\x92" "3#d deg)"), "scaled label '%s'", lab);
        so_plot_scaled_label(lab, sizeof lab, "count", 3);
        tap_ok(!strcmp(lab, "count (10#u3#d)"), "scaled label without unit '%s'", lab);
        so_plot_scaled_label(lab, sizeof lab, "a#b (N)", 0);
        tap_ok(!strcmp(lab, "a##b (N)"), "unscaled label escaped '%s'", lab);
    }

    so_motion *inv = make_table("inv_swing", 101, 0.0, 1, 1);
    so_motion *fwd = make_table("for_swing", 101, 0.15, 0, 1);
    so_motion *pas = make_table("for_pass_swing", 81, -0.2, 0, 1);
    if (!inv || !fwd || !pas) {
        tap_ok(0, "so_motion_create");
        return tap_done();
    }

    /* (a) torques, PNG of the requested size */
    snprintf(path, sizeof path, "%s/torques.png", dir);
    so_plot_opts o = {0};
    o.width = 800;
    o.height = 1000;
    int rc = so_plot_torques(path, inv, &o, &err);
    tap_ok(rc == SO_OK, "torque plot written (rc %d, '%s')", rc, err.msg);
    int hdr = png_header(path, &w, &h);
    tap_ok(hdr && w == 800 && h == 1000,
           "torques.png: PNG signature, IHDR %ux%u (want 800x1000)", w, h);
    tap_ok(count_temp_files(dir) == 0, "no temporary files after the torque plot");

    /* (b) angle overlay, PNG; default size 1000 x (300 + 3*300) */
    const so_motion *three[3] = {inv, fwd, pas};
    snprintf(path, sizeof path, "%s/angles.png", dir);
    rc = so_plot_angles(path, three, NULL, 3, NULL, &err);
    tap_ok(rc == SO_OK, "angle overlay written (rc %d, '%s')", rc, err.msg);
    hdr = png_header(path, &w, &h);
    tap_ok(hdr && w == 1000 && h == 1200,
           "angles.png: IHDR %ux%u (want default 1000x1200)", w, h);

#ifdef HAVE_LIBPNG
    rgb_image img = {0};
    if (png_load(path, &img)) {
        const unsigned char *c0 = pixel(&img, 0, 0), *c1 = pixel(&img, img.w - 1, img.h - 1);
        tap_ok(c0[0] == 255 && c0[1] == 255 && c0[2] == 255 && c1[0] == 255 && c1[1] == 255 &&
                   c1[2] == 255,
               "white background at the corners");
        /* second table blue (0,114,178), third vermillion (213,94,0) */
        colour_stats blue = colour_scan(&img, 0, 114, 178, 40);
        colour_stats verm = colour_scan(&img, 213, 94, 0, 40);
        tap_ok(blue.count > 2000 && blue.xmax - blue.xmin > img.w / 2,
               "table 2 drawn in blue: %ld px spanning x %d..%d", blue.count, blue.xmin,
               blue.xmax);
        tap_ok(verm.count > 2000 && verm.xmax - verm.xmin > img.w / 2,
               "table 3 drawn in vermillion: %ld px spanning x %d..%d", verm.count, verm.xmin,
               verm.xmax);
        /* all three panels carry blue: rows in the top and bottom thirds */
        tap_ok(blue.ymin < img.h / 3 && blue.ymax > 2 * img.h / 3,
               "blue lines in top and bottom panels (y %d..%d of %d)", blue.ymin, blue.ymax,
               img.h);
        free(img.px);
    } else
        tap_ok(0, "decode angles.png");

    /* Geometry: y = x rises to the right (image y grows downwards), so blue
     * pixels have x/y correlation near -1; y = -x gives +1. */
    double xs[50], up[50], down[50];
    for (int i = 0; i < 50; i++) {
        xs[i] = i / 49.0;
        up[i] = xs[i];
        down[i] = -xs[i];
    }
    const double *ys[2] = {up, down};
    const double want[2] = {-1, 1};
    for (int k = 0; k < 2; k++) {
        /* unlabelled: no legend sample among the blue pixels */
        so_plot_line line = {xs, ys[k], 50, NULL, 1, 3.0};
        snprintf(path, sizeof path, "%s/line%d.png", dir, k);
        so_plot_opts lo = {0};
        lo.width = 600;
        lo.height = 600;
        rc = so_plot_series(path, &line, 1, "x (-)", "y (-)", "", &lo, &err);
        rgb_image li = {0};
        if (rc == SO_OK && png_load(path, &li)) {
            colour_stats st = colour_scan(&li, 0, 114, 178, 40);
            tap_ok(st.count > 500 && fabs(st.corr - want[k]) < 0.01,
                   "series y=%sx: %ld blue px, corr(x,y) = %.4f (want %.0f +- 0.01)",
                   k ? "-" : "", st.count, st.corr, want[k]);
            free(li.px);
        } else
            tap_ok(0, "series plot %d (rc %d, '%s')", k, rc, err.msg);
    }

    /* Radians are converted: the same motion stored in rad gives the same
     * picture as in deg; marked as degrees (no conversion) it does not. */
    {
        so_motion *deg = make_table("same", 61, 0.3, 0, 1);
        so_motion *rad = make_table("same", 61, 0.3, 0, 0);
        char pd[512], pr[512], pw[512];
        snprintf(pd, sizeof pd, "%s/deg.png", dir);
        snprintf(pr, sizeof pr, "%s/rad.png", dir);
        snprintf(pw, sizeof pw, "%s/wrong.png", dir);
        so_plot_opts so = {0};
        so.title = "same";
        int r1 = so_plot_angles(pd, (const so_motion *const *)&deg, NULL, 1, &so, &err);
        int r2 = so_plot_angles(pr, (const so_motion *const *)&rad, NULL, 1, &so, &err);
        rad->in_degrees = 1;
        int r3 = so_plot_angles(pw, (const so_motion *const *)&rad, NULL, 1, &so, &err);
        rgb_image a = {0}, b = {0}, c = {0};
        if (!r1 && !r2 && !r3 && png_load(pd, &a) && png_load(pr, &b) && png_load(pw, &c) &&
            a.w == b.w && a.h == b.h && a.w == c.w && a.h == c.h) {
            long dab = 0, dac = 0, npx = (long)a.w * a.h;
            for (long i = 0; i < 3 * npx; i += 3) {
                dab += memcmp(a.px + i, b.px + i, 3) != 0;
                dac += memcmp(a.px + i, c.px + i, 3) != 0;
            }
            tap_ok(dab <= npx / 1000, "rad table plotted in degrees: %ld of %ld px differ", dab,
                   npx);
            tap_ok(dac > npx / 100, "control (rad values taken as deg) differs: %ld px", dac);
        } else
            tap_ok(0, "deg/rad plots (rc %d %d %d)", r1, r2, r3);
        free(a.px);
        free(b.px);
        free(c.px);
        so_motion_free(deg);
        so_motion_free(rad);
    }
#else
    tap_skip("libpng not available: pixel checks skipped");
#endif

    /* SVG and PDF */
    snprintf(path, sizeof path, "%s/angles.svg", dir);
    const char *labels[2] = {"inverse #1", "forward"};
    rc = so_plot_angles(path, three, labels, 2, NULL, &err);
    long len = 0;
    char *svg = slurp(path, &len);
    tap_ok(rc == SO_OK && svg && !strncmp(svg, "<?xml", 5) && strstr(svg, "<svg") &&
               strstr(svg, "</svg>"),
           "angles.svg: XML prolog, <svg ...> and </svg> (rc %d, %ld bytes)", rc, len);
    {
        /* PLplot's own SVG device (the default figure's, issue 17): the
         * page in points (0.75 per pixel of the 1000 x 1200 default), text
         * as text, and the lines where the PNG has them: the second table
         * blue across the width and in the top and bottom panels, the
         * third left out (two labels: two tables) */
        double ph = 0;
        colour_stats blue = svg_scan(svg, "#0072B2", &ph);
        colour_stats verm = svg_scan(svg, "#D55E00", NULL);
        tap_ok(svg && strstr(svg, "viewBox=\"0 0 750 900\"") && strstr(svg, "<text") &&
                   !strstr(svg, "<path"),
               "angles.svg: PLplot's SVG device, 750 x 900 pt, text as <text>, no glyph paths");
        tap_ok(blue.count > 100 && blue.xmax - blue.xmin > 750 / 2 && blue.ymin < ph / 3 &&
                   blue.ymax > 2 * ph / 3 && verm.count == 0,
               "angles.svg: table 2 in blue, %ld vertices, x %d..%d, y %d..%d of %.0f; table 3 "
               "not drawn (%ld)", blue.count, blue.xmin, blue.xmax, blue.ymin, blue.ymax, ph,
               verm.count);
    }
    free(svg);
    /* the geometry in SVG as in PNG: y = x rises to the right */
    for (int k = 0; k < 2; k++) {
        double xs[50], ys[50];
        for (int i = 0; i < 50; i++) {
            xs[i] = i / 49.0;
            ys[i] = k ? -xs[i] : xs[i];
        }
        so_plot_line line = {xs, ys, 50, NULL, 1, 3.0};
        snprintf(path, sizeof path, "%s/line%d.svg", dir, k);
        so_plot_opts lo = {0};
        lo.width = 600;
        lo.height = 600;
        rc = so_plot_series(path, &line, 1, "x (-)", "y (-)", "", &lo, &err);
        char *ls = rc == SO_OK ? slurp(path, NULL) : NULL;
        colour_stats st = svg_scan(ls, "#0072B2", NULL);
        tap_ok(st.count >= 10 && fabs(st.corr - (k ? 1 : -1)) < 1e-3,
               "series y=%sx in SVG: %ld blue vertices, corr(x,y) = %.5f (want %d +- 1e-3)",
               k ? "-" : "", st.count, st.corr, k ? 1 : -1);
        free(ls);
    }
    snprintf(path, sizeof path, "%s/torques.pdf", dir);
    rc = so_plot_torques(path, inv, NULL, &err);
    char *pdf = slurp(path, &len);
    tap_ok(rc == SO_OK && pdf && !strncmp(pdf, "%PDF-", 5) && len > 1000,
           "torques.pdf starts with %%PDF- (%ld bytes)", len);
    free(pdf);
    tap_ok(count_temp_files(dir) == 0, "no temporary files after all plots (%d)",
           count_temp_files(dir));

    /* Bad input: missing columns -> SO_EINPUT naming table and column, no
     * output file. */
    snprintf(path, sizeof path, "%s/missing.png", dir);
    so_error_clear(&err);
    rc = so_plot_torques(path, fwd, NULL, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "for_swing") && strstr(err.msg, "hip_angle_torque"),
           "torques of a table without them: rc %d, '%s'", rc, err.msg);
    tap_ok(!file_exists(path), "no output file after the error");
    static const char *const few[] = {"time", "hip_angle", "knee_angle"};
    so_motion *part = so_motion_create(5, 3, few);
    for (int r = 0; r < 5; r++) so_motion_set(part, r, 0, 0.1 * r);
    snprintf(part->name, sizeof part->name, "partial");
    const so_motion *two[2] = {inv, part};
    rc = so_plot_angles(path, two, NULL, 2, NULL, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "partial") && strstr(err.msg, "'ankle_angle'"),
           "overlay with a table lacking ankle_angle: '%s'", err.msg);
    tap_ok(!file_exists(path) && count_temp_files(dir) == 0, "still no output, no temp files");
    so_motion_free(part);

    /* Bad output names. */
    snprintf(path, sizeof path, "%s/plot.jpg", dir);
    rc = so_plot_torques(path, inv, NULL, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "extension") && !file_exists(path),
           "unknown extension: '%s'", err.msg);
    char under_file[600];
    snprintf(under_file, sizeof under_file, "%s/torques.png/x.png", dir);
    rc = so_plot_torques(under_file, inv, NULL, &err);
    tap_ok(rc == SO_EINPUT, "unwritable location returns an error, process alive: '%s'",
           err.msg);

    /* All-NaN data is refused before any file is made. */
    double nx[3] = {0, 1, 2}, ny[3] = {NAN, NAN, NAN};
    so_plot_line nl = {nx, ny, 3, "nan", -1, 0};
    snprintf(path, sizeof path, "%s/nan.png", dir);
    rc = so_plot_series(path, &nl, 1, "x", "y", "t", NULL, &err);
    tap_ok(rc == SO_EINPUT && !file_exists(path), "all-NaN series: '%s'", err.msg);

    /* Four threads at once: the mutex serialises PLplot. */
    thread_job jobs[4];
    pthread_t th[4];
    for (int i = 0; i < 4; i++) {
        snprintf(jobs[i].path, sizeof jobs[i].path, "%s/thread%d.png", dir, i);
        jobs[i].mo = inv;
        jobs[i].rc = -1;
        pthread_create(&th[i], NULL, thread_plot, &jobs[i]);
    }
    int all = 1;
    long size0 = -1;
    for (int i = 0; i < 4; i++) {
        pthread_join(th[i], NULL);
        unsigned tw, thh;
        all &= jobs[i].rc == 0 && png_header(jobs[i].path, &tw, &thh) && tw == 1000 &&
               thh == 1200;
        if (i == 0) size0 = file_size(jobs[i].path);
        else all &= file_size(jobs[i].path) == size0;
    }
    tap_ok(all, "4 concurrent plots: all valid 1000x1200 PNGs of equal size (%ld bytes)",
           size0);
    tap_ok(count_temp_files(dir) == 0, "no temporary files after the threads");

    so_motion_free(inv);
    so_motion_free(fwd);
    so_motion_free(pas);
    if (!getenv("SWINGOPT_KEEP_PLOTS")) scratch_remove(dir);
    else printf("# plots kept in %s\n", dir);
    return tap_done();
}
