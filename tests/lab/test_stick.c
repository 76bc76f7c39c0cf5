/* Stick figures: the points of a pose against a hand derivation from
 * problems/leg_model.sd, segment lengths under any pose, the picture's
 * equal scales and colours, errors, and `swingopt plot --stick`. */
#include "tap.h"
#include "lab_util.h"

#include "swingopt/prepare.h"
#include "swingopt/stick.h"
#include "../traj_util.h"

#include <stdint.h>
#ifdef HAVE_LIBPNG
#include <png.h>
#endif

static int png_size(const char *path, unsigned *w, unsigned *h)
{
    unsigned char b[24];
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    size_t got = fread(b, 1, sizeof b, fp);
    fclose(fp);
    if (got != sizeof b || memcmp(b, "\x89PNG\r\n\x1a\n", 8) || memcmp(b + 12, "IHDR", 4)) return 0;
    *w = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
    *h = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
    return 1;
}

/* pixels near the colour (r,g,b), or -1 without libpng / on error */
static long count_colour(const char *path, int r, int g, int b, int tol)
{
#ifdef HAVE_LIBPNG
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path)) return -1;
    pi.format = PNG_FORMAT_RGB;
    unsigned char *px = malloc(PNG_IMAGE_SIZE(pi));
    png_color white = {255, 255, 255};
    if (!px || !png_image_finish_read(&pi, &white, px, 0, NULL)) {
        free(px);
        png_image_free(&pi);
        return -1;
    }
    long n = 0;
    for (size_t i = 0; i < (size_t)pi.width * pi.height; i++)
        if (abs(px[3 * i] - r) <= tol && abs(px[3 * i + 1] - g) <= tol && abs(px[3 * i + 2] - b) <= tol) n++;
    free(px);
    return n;
#else
    (void)path; (void)r; (void)g; (void)b; (void)tol;
    return -1;
#endif
}

static void near_pt(const double got[2], double x, double y, const char *what)
{
    tap_ok(fabs(got[0] - x) < 1e-12 && fabs(got[1] - y) < 1e-12, "%s at (%.6f, %.6f), want (%.6f, %.6f)", what,
           got[0], got[1], x, y);
}

int main(void)
{
    const char *exe = tap_env("SWINGOPT_EXE", "build/src/cli/swingopt");
    so_error err = {0};
    so_model *m = so_model_default(&err);
    if (!m) return tap_ok(0, "default model: %s", err.msg), tap_done();
    so_data *d = so_data_create(m);
    so_stick_geom g;
    tap_ok(so_stick_geometry(m, &g, &err) == SO_OK, "geometry of the built-in leg");

    /* Upright pose, by hand from leg_model.sd: the pelvis origin at the
     * ground origin; hip 0.0707 m behind and 0.0661 m below it (pelvis COM
     * at -btj, hip at inbtojoint of the femur); knee 0.18777 + 0.24588 m
     * lower; ankle 0.18854 + 0.243 m lower; heel and toe 0.069 m below the
     * ankle, 0.050 m behind and 0.219 m in front (calcn COM at ankle +
     * (0.034, -0.020), heel/toe at COM + (-0.084, -0.049) / (0.185, -0.049)). */
    double q[SO_MAX_DOF] = {0}, p[SO_STICK_NPOINTS][2];
    so_stick_points(m, d, &g, q, p);
    const double hx = -0.0707, hy = -0.0661, ky = hy - 0.43365, ay = ky - 0.43154;
    near_pt(p[SO_STICK_PELVIS], 0, 0, "upright: pelvis origin");
    near_pt(p[SO_STICK_HIP], hx, hy, "upright: hip");
    near_pt(p[SO_STICK_KNEE], hx, ky, "upright: knee");
    near_pt(p[SO_STICK_ANKLE], hx, ay, "upright: ankle");
    near_pt(p[SO_STICK_HEEL], hx - 0.050, ay - 0.069, "upright: heel");
    near_pt(p[SO_STICK_TOE], hx + 0.219, ay - 0.069, "upright: toe");

    /* translations move everything; hip flexion swings the knee forward */
    const int tx = so_model_dof(m, "pelvis_tx"), ty = so_model_dof(m, "pelvis_ty"),
              hip = so_model_dof(m, "hip_angle");
    q[tx] = 0.5;
    q[ty] = 0.9;
    q[hip] = M_PI / 6;
    so_stick_points(m, d, &g, q, p);
    near_pt(p[SO_STICK_HIP], 0.5 + hx, 0.9 + hy, "translated: hip");
    near_pt(p[SO_STICK_KNEE], 0.5 + hx + 0.43365 * sin(M_PI / 6), 0.9 + hy - 0.43365 * cos(M_PI / 6),
            "hip flexed 30 deg: knee forward of the hip");

    /* lengths under arbitrary poses */
    srand(7);
    double worst = 0;
    for (int trial = 0; trial < 50; trial++) {
        for (int i = 0; i < m->ndof; i++) q[i] = (rand() / (double)RAND_MAX - 0.5) * 3.0;
        so_stick_points(m, d, &g, q, p);
        /* the foot: heel to ball 0.179 m, ball to toe tip 0.090 m (the
         * toes may bend at the ball, never stretch) */
        const int H = SO_STICK_HEEL, B = SO_STICK_BALL, T = SO_STICK_TOE;
        const double L[5] = {hypot(p[0][0] - p[1][0], p[0][1] - p[1][1]) - hypot(0.0707, 0.0661),
                             hypot(p[1][0] - p[2][0], p[1][1] - p[2][1]) - 0.43365,
                             hypot(p[2][0] - p[3][0], p[2][1] - p[3][1]) - 0.43154,
                             hypot(p[H][0] - p[B][0], p[H][1] - p[B][1]) - 0.179,
                             hypot(p[B][0] - p[T][0], p[B][1] - p[T][1]) - 0.090};
        for (int k = 0; k < 5; k++) worst = fmax(worst, fabs(L[k]));
    }
    tap_ok(worst < 1e-12, "segment lengths fixed in 50 random poses (worst %.2g m)", worst);

    /* the picture */
    char dir[256];
    if (!scratch(dir, sizeof dir, "stick")) return tap_ok(0, "scratch"), tap_done();
    so_traj *s = NULL, *s2 = NULL;
    if (so_swing_default(m, &s, &err)) return tap_ok(0, "default swing: %s", err.msg), tap_done();
    /* issue 15 item 5: the foot on the ground at the swing's contacts.  At
     * toe-off (first sample) the ball of the foot, the lowest point, and at
     * heel strike (last sample) the heel are within 1 cm and 2.5 cm of the
     * ground: the synthetic landmarks are readings good to ~2 deg, and 2 deg
     * of hip flexion alone moves the heel 1.3 cm at heel strike.  The
     * rigid toe tip of the old drawing was 7.6 cm under the ground. */
    {
        double pt[SO_STICK_NPOINTS][2], tip[3];
        so_stick_points(m, d, &g, s->q, pt);
        const double to = so_stick_lowest(pt);
        tap_ok(fabs(to) < 0.01, "toe-off: lowest foot point %.4f m, within 1 cm of the ground", to);
        tap_ok(fabs(pt[SO_STICK_BALL][1] - to) < 1e-12, "toe-off: the lowest point is the ball (%.4f m)",
               pt[SO_STICK_BALL][1]);
        tap_ok(fabs(pt[SO_STICK_TOE][1] - fmin(0.0, pt[SO_STICK_BALL][1])) < 1e-12,
               "toe-off: the toes bend at the ball, tip on the ground or flat at the ball (%.4f m)",
               pt[SO_STICK_TOE][1]);
        tap_ok(fabs(hypot(pt[SO_STICK_TOE][0] - pt[SO_STICK_BALL][0], pt[SO_STICK_TOE][1] - pt[SO_STICK_BALL][1]) -
                    0.090) < 1e-9, "toe-off: the bent toes keep their 0.090 m length");
        so_body_point(m, d, s->q, g.foot, g.toe, tip);
        tap_ok(tip[1] < -0.07, "toe-off: a rigid toe tip would be %.4f m under the ground", tip[1]);
        so_stick_points(m, d, &g, s->q + (size_t)(s->n - 1) * s->ndof, pt);
        const double hs = so_stick_lowest(pt);
        tap_ok(fabs(hs) < 0.025, "heel strike: lowest foot point %.4f m, within 2.5 cm of the ground", hs);
        tap_ok(fabs(pt[SO_STICK_HEEL][1] - hs) < 1e-12, "heel strike: the lowest point is the heel");
    }
    s2 = traj_dup(s);
    for (int k = 0; k < s2->n; k++) s2->q[(size_t)k * s2->ndof + hip] += 10 * M_PI / 180;
    char one[400], two[400];
    snprintf(one, sizeof one, "%s/one.png", dir);
    snprintf(two, sizeof two, "%s/two.png", dir);
    so_stick_opts so;
    so_stick_defaults(&so);
    so_stick_info info;
    const so_traj *pair[2] = {s, s2};
    const char *labels[2] = {"data", "hip + 10 deg"};
    int rc = so_plot_stick(one, m, pair, labels, 1, &so, &info, &err);
    tap_ok(rc == SO_OK, "one swing drawn (%s)", err.msg);
    unsigned w = 0, h = 0;
    tap_ok(png_size(one, &w, &h) && (int)w == info.width && (int)h == info.height,
           "PNG is %ux%u, info says %dx%d", w, h, info.width, info.height);
    tap_ok(fabs(info.px_per_m_x / info.px_per_m_y - 1) < 0.01, "equal scales: %.2f px/m in x, %.2f in y",
           info.px_per_m_x, info.px_per_m_y);
    TAP_NEAR(info.dt, (s->t[s->n - 1] - s->t[0]) / 10, 1e-12, "11 poses: time between them");
    double low = INFINITY;
    for (int k = 0; k < s->n; k++) {
        so_stick_points(m, d, &g, s->q + (size_t)k * s->ndof, p);
        low = fmin(low, fmin(p[SO_STICK_HEEL][1], p[SO_STICK_TOE][1]));
    }
    TAP_NEAR(info.lowest_foot[0], low, 1e-12, "lowest heel/toe height of the swing");
    tap_ok(info.ymin < fmin(0.0, low) && info.ymax > 0.9, "window holds the ground and the pelvis (y %.3f to %.3f)",
           info.ymin, info.ymax);
    tap_ok(info.belt_speed == 0.0, "built-in swing travels forward: no shift (belt %g m/s)", info.belt_speed);
    rc = so_plot_stick(two, m, pair, labels, 2, &so, &info, &err);
    tap_ok(rc == SO_OK, "two swings overlaid (%s)", err.msg);
    {
        /* pelvis held in place (treadmill-like): shifted by 1.3 m/s, so the
         * window widens by about 1.3 m/s x the swing's duration */
        so_traj *still = traj_dup(s);
        for (int k = 0; k < still->n; k++) {
            still->q[(size_t)k * still->ndof + tx] = s->q[tx];
            still->u[(size_t)k * still->ndof + tx] = 0;
        }
        char p3[400];
        snprintf(p3, sizeof p3, "%s/still.png", dir);
        so_stick_info i0, i1;
        const so_traj *one_s[1] = {still};
        int r0 = so_plot_stick(p3, m, one_s, NULL, 1, &so, &i1, &err);
        so_stick_opts off = so;
        off.belt_speed = 0;
        int r1 = so_plot_stick(p3, m, one_s, NULL, 1, &off, &i0, &err);
        const double T = s->t[s->n - 1] - s->t[0];
        tap_ok(r0 == SO_OK && r1 == SO_OK && i1.belt_speed == SO_STICK_BELT_SPEED && i0.belt_speed == 0 &&
                   fabs((i1.xmax - i1.xmin) - (i0.xmax - i0.xmin)) < 1.3 * T * 1.1 + 1e-9 &&
                   (i1.xmax - i1.xmin) - (i0.xmax - i0.xmin) > 0.5 * 1.3 * T,
               "pelvis held: automatic shift %.2f m/s widens the window from %.3f to %.3f m (swing %.3f s)",
               i1.belt_speed, i0.xmax - i0.xmin, i1.xmax - i1.xmin, T);
        so_traj_delete(still);
    }
    long v1 = count_colour(one, 213, 94, 0, 40), v2 = count_colour(two, 213, 94, 0, 40);
    long k1 = count_colour(one, 0, 0, 0, 60), k2 = count_colour(two, 0, 0, 0, 60);
    if (v1 < 0) {
        tap_skip("pixel colours: built without libpng");
    } else {
        tap_ok(v1 == 0 && v2 > 500, "vermillion only with the second swing (%ld and %ld pixels)", v1, v2);
        tap_ok(k1 > 2000 && k2 > 2000, "black first swing drawn in both (%ld, %ld pixels)", k1, k2);
    }

    /* errors: no file left behind */
    char bad[400];
    snprintf(bad, sizeof bad, "%s/three.png", dir);
    const so_traj *three[3] = {s, s, s};
    rc = so_plot_stick(bad, m, three, NULL, 3, &so, NULL, &err);
    tap_ok(rc == SO_EINPUT && !exists(dir, "three.png"), "three swings refused: %s", err.msg);
    so.frames = 1;
    rc = so_plot_stick(bad, m, pair, NULL, 1, &so, NULL, &err);
    tap_ok(rc == SO_EINPUT && !exists(dir, "three.png"), "one frame refused: %s", err.msg);
    so.frames = 11;
    snprintf(bad, sizeof bad, "%s/x.bmp", dir);
    rc = so_plot_stick(bad, m, pair, NULL, 1, &so, NULL, &err);
    tap_ok(rc == SO_EINPUT && !exists(dir, "x.bmp"), "unknown extension refused: %s", err.msg);
    {
        const char *txt = so_model_default_text();
        char *t2 = malloc(strlen(txt) + 16);
        strcpy(t2, txt);
        char *at = strstr(t2, "body = calcn");
        if (at) memcpy(at + 7, "footx", 5);
        so_model *m2 = at ? so_model_parse(t2, "renamed.sd", &err) : NULL;
        so_stick_geom g2;
        so_error e2 = {0};
        /* a foot under another name is the body the ankle coordinate moves
         * (how an imported model's talus_r is found) */
        tap_ok(m2 && so_stick_geometry(m2, &g2, &e2) == SO_OK && g2.foot == so_model_body(m2, "footx"),
               "a model without calcn: the ankle's body footx is the foot");
        /* with no ankle coordinate to go by, refused by name */
        int ankle = m2 ? so_model_role_dof(m2, SO_ROLE_ANKLE) : -1;
        if (ankle >= 0) m2->dof_role[ankle] = SO_ROLE_NONE;
        tap_ok(m2 && ankle >= 0 && so_stick_geometry(m2, &g2, &e2) == SO_EINPUT && strstr(e2.msg, "'calcn'"),
               "a model without calcn or an ankle coordinate: %s", e2.msg);
        so_model_free(m2);
        free(t2);
    }

    /* the command */
    char mot[400], mot2[400];
    snprintf(mot, sizeof mot, "%s/a.mot", dir);
    snprintf(mot2, sizeof mot2, "%s/b.mot", dir);
    so_prepare_write(m, s, "a", mot, NULL, &err);
    so_prepare_write(m, s2, "b", mot2, NULL, &err);
    rc = run("'%s' plot --stick '%s' '%s' --out '%s/cli.png' --quiet", exe, mot, mot2, dir);
    tap_ok(rc == 0 && png_size(two, &w, &h) && exists(dir, "cli.png"), "swingopt plot --stick A B: exit %d", rc);
    if (count_colour(two, 0, 0, 0, 0) >= 0) {
        char cli[400];
        snprintf(cli, sizeof cli, "%s/cli.png", dir);
        long vc = count_colour(cli, 213, 94, 0, 40);
        tap_ok(vc > 500, "the command overlays the second file (%ld vermillion pixels)", vc);
    }
    rc = run("'%s' plot --stick '%s' '%s' '%s' --out '%s/c3.png' 2>/dev/null", exe, mot, mot, mot, dir);
    tap_ok(rc == 2 && !exists(dir, "c3.png"), "three files: exit %d (want 2)", rc);
    rc = run("'%s' plot --stick '%s' --frames 1 --out '%s/c4.png' 2>/dev/null", exe, mot, dir);
    tap_ok(rc == 2 && !exists(dir, "c4.png"), "--frames 1: exit %d (want 2)", rc);
    rc = run("'%s' plot '%s' --frames 5 --out '%s/c5.png' 2>/dev/null", exe, mot, dir);
    tap_ok(rc == 2 && !exists(dir, "c5.png"), "--frames without --stick: exit %d (want 2)", rc);
    rc = run("'%s' plot '%s' --belt-speed 1 --out '%s/c7.png' 2>/dev/null", exe, mot, dir);
    tap_ok(rc == 2 && !exists(dir, "c7.png"), "--belt-speed without --stick: exit %d (want 2)", rc);
    rc = run("'%s' plot --stick '%s' --belt-speed 0 --frames 5 --out '%s/c8.png' --quiet", exe, mot, dir);
    tap_ok(rc == 0 && exists(dir, "c8.png"), "--stick --belt-speed 0 --frames 5: exit %d", rc);
    rc = run("'%s' plot --stick '%s/none.mot' --out '%s/c6.png' 2>/dev/null", exe, dir, dir);
    tap_ok(rc == 2 && !exists(dir, "c6.png"), "missing file: exit %d (want 2)", rc);

    rm_tree(dir);
    so_traj_delete(s);
    so_traj_delete(s2);
    so_data_free(d);
    so_model_free(m);
    return tap_done();
}
