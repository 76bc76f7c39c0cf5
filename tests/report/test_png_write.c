/* The PNG writer behind every PNG plot (src/report/png_write.c) and the
 * plot start-up preload: exact pixel round trips through libpng's own
 * decoder (odd sizes, padded rows, the ignored top byte), errors without
 * output, a preload that leaves the next plot byte for byte as it
 * would have been, and the two halves compressed at once forming one zlib
 * stream no larger than a single one. */
#include "../tap.h"
#include "report_util.h"

#include "report/png_write.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"

#include <png.h>
#include <pthread.h>
#include <zlib.h>

/* Round trip of a w x h page with stride - 4w bytes of padding per row. */
static void round_trip(const char *dir, int w, int h, int pad, unsigned seed)
{
    const int stride = 4 * w + pad;
    unsigned char *page = malloc((size_t)stride * (size_t)h);
    unsigned char *want = malloc((size_t)w * (size_t)h * 3);
    if (!page || !want) {
        tap_ok(0, "malloc");
        free(page);
        free(want);
        return;
    }
    unsigned x = seed;
    for (int i = 0; i < stride * h; i++) { /* padding and top bytes random too */
        x = x * 1664525u + 1013904223u;
        page[i] = (unsigned char)(x >> 24);
    }
    for (int r = 0; r < h; r++)
        for (int c = 0; c < w; c++) {
            uint32_t word;
            memcpy(&word, page + (size_t)r * stride + 4 * (size_t)c, 4);
            unsigned char *p = want + 3 * ((size_t)r * w + c);
            p[0] = (unsigned char)(word >> 16);
            p[1] = (unsigned char)(word >> 8);
            p[2] = (unsigned char)word;
        }
    char path[512];
    snprintf(path, sizeof path, "%s/rt_%dx%d.png", dir, w, h);
    so_error err = {0};
    int rc = so_png_write_xrgb32(path, path, page, w, h, stride, &err);
    rgb_image img = {0};
    unsigned hw = 0, hh = 0;
    int ok = rc == SO_OK && png_header(path, &hw, &hh) && png_load(path, &img);
    long differ = -1;
    if (ok && img.w == w && img.h == h) {
        differ = 0;
        for (size_t i = 0; i < (size_t)w * h * 3; i++) differ += img.px[i] != want[i];
    }
    tap_ok(ok && hw == (unsigned)w && hh == (unsigned)h && differ == 0,
           "%dx%d page, %d bytes row padding: IHDR %ux%u, %ld of %d bytes differ after decoding "
           "(rc %d '%s')",
           w, h, pad, hw, hh, differ, w * h * 3, rc, err.msg);
    free(img.px);
    free(page);
    free(want);
}

static const char *const labels[] = {"time", "hip_angle", "knee_angle", "ankle_angle"};

static so_motion *table(double phase)
{
    so_motion *mo = so_motion_create(61, 4, labels);
    if (!mo) return NULL;
    mo->in_degrees = 1;
    for (int r = 0; r < 61; r++) {
        const double t = 0.45 * r / 60;
        so_motion_set(mo, r, 0, t);
        so_motion_set(mo, r, 1, 30 * sin(7 * t + phase));
        so_motion_set(mo, r, 2, -60 * sin(7 * t) * sin(7 * t + phase));
        so_motion_set(mo, r, 3, 5 * cos(14 * t));
    }
    return mo;
}

static void *preload(void *arg)
{
    (void)arg;
    so_plot_preload(NULL);
    return NULL;
}

/* The page is compressed in two halves at once (png_write.c), the bottom
 * one primed with the 32 kB before it.  A page whose rows repeat every 8
 * rows of noise (19 kB, inside the 32 kB window) shows whether the
 * priming works: a single zlib stream
 * codes the 8 noisy rows once and matches the rest; a bottom half without
 * the dictionary would code them again (twice the size).  The file must
 * hold one IDAT that inflates, as one stream, to exactly the filtered rows. */
static void halves(const char *dir)
{
    const int w = 800, h = 600, stride = 4 * w;
    const size_t rowlen = 3 * (size_t)w + 1;
    unsigned char *page = malloc((size_t)stride * h), *raw = malloc(rowlen * h);
    unsigned char *one = malloc(compressBound((uLong)(rowlen * h))), *back = malloc(rowlen * h + 1);
    if (!page || !raw || !one || !back) {
        tap_ok(0, "malloc");
        free(page); free(raw); free(one); free(back);
        return;
    }
    unsigned x = 7u;
    for (int r = 0; r < 8; r++)
        for (int i = 0; i < stride; i++) {
            x = x * 1664525u + 1013904223u;
            page[(size_t)r * stride + i] = (unsigned char)(x >> 24);
        }
    for (int r = 8; r < h; r++) memcpy(page + (size_t)r * stride, page + (size_t)(r % 8) * stride, (size_t)stride);
    for (int r = 0; r < h; r++) {
        unsigned char *d = raw + rowlen * r;
        d[0] = 0;
        for (int c = 0; c < w; c++) {
            uint32_t word;
            memcpy(&word, page + (size_t)r * stride + 4 * (size_t)c, 4);
            d[1 + 3 * c] = (unsigned char)(word >> 16);
            d[2 + 3 * c] = (unsigned char)(word >> 8);
            d[3 + 3 * c] = (unsigned char)word;
        }
    }
    uLongf n1 = compressBound((uLong)(rowlen * h));
    int zr = compress2(one, &n1, raw, (uLong)(rowlen * h), 3);
    char path[512];
    snprintf(path, sizeof path, "%s/halves.png", dir);
    so_error err = {0};
    int rc = so_png_write_xrgb32(path, NULL, page, w, h, stride, &err);
    long n = 0;
    unsigned char *f = (unsigned char *)slurp(path, &n);
    /* signature, IHDR (8 + 13 + 4), then the IDAT, then IEND */
    long idat = -1, at = 8 + 25, chunks = 0;
    int inflated = 0;
    uLongf nb = rowlen * h + 1;
    if (f && n > at + 12 && !memcmp(f + at + 4, "IDAT", 4)) {
        idat = (long)be32(f + at);
        for (long q = 8; q + 12 <= n; q += 12 + (long)be32(f + q)) chunks++;
        if (at + 12 + idat <= n)
            inflated = uncompress(back, &nb, f + at + 8, (uLong)idat) == Z_OK && nb == rowlen * h &&
                       !memcmp(back, raw, nb);
    }
    tap_ok(rc == SO_OK && zr == Z_OK && chunks == 3 && inflated && idat > 0 && idat <= (long)(1.02 * n1) + 64,
           "%dx%d page of 8 repeating noisy rows: one IDAT of %ld bytes (a single zlib stream: %lu), "
           "%ld chunks, inflates to the %zu filtered row bytes: %s (rc %d '%s')",
           w, h, idat, (unsigned long)n1, chunks, rowlen * h, inflated ? "yes" : "no", rc, err.msg);
    free(f);
    free(page);
    free(raw);
    free(one);
    free(back);
}

int main(void)
{
    char dir[256];
    if (!scratch_dir(dir, sizeof dir, "png")) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }

    round_trip(dir, 1, 1, 0, 1u);
    round_trip(dir, 37, 23, 12, 2u);
    round_trip(dir, 640, 480, 0, 3u);
    halves(dir);

    /* errors: no file, the name given for messages in the message */
    unsigned char px[16] = {0};
    char path[600];
    so_error err = {0};
    snprintf(path, sizeof path, "%s/no/such/dir/x.png", dir);
    int rc = so_png_write_xrgb32(path, "final.png", px, 2, 2, 8, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "final.png") && strstr(err.msg, "cannot write") &&
               !file_exists(path),
           "unwritable file: SO_EINPUT naming the final file, no output ('%s')", err.msg);
    snprintf(path, sizeof path, "%s/bad.png", dir);
    rc = so_png_write_xrgb32(path, NULL, px, 2, 2, 7, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "7 bytes per row") && !file_exists(path),
           "stride shorter than a row rejected ('%s')",
           err.msg);
    rc = so_png_write_xrgb32(path, NULL, px, 0, 2, 8, &err);
    tap_ok(rc == SO_EINPUT && !file_exists(path), "empty page rejected ('%s')", err.msg);

    /* preload: the next plot is byte-identical to one without it, also
     * when the preload runs in another thread at the same time */
    so_motion *a = table(0.0), *b = table(0.4);
    const so_motion *tabs[2] = {a, b};
    char p1[600], p2[600], p3[600];
    snprintf(p1, sizeof p1, "%s/plain.png", dir);
    snprintf(p2, sizeof p2, "%s/after_preload.png", dir);
    snprintf(p3, sizeof p3, "%s/during_preload.png", dir);
    int r1 = so_plot_angles(p1, tabs, NULL, 2, NULL, &err);
    so_plot_preload(NULL);
    int r2 = so_plot_angles(p2, tabs, NULL, 2, NULL, &err);
    pthread_t th;
    int started = pthread_create(&th, NULL, preload, NULL) == 0;
    int r3 = so_plot_angles(p3, tabs, NULL, 2, NULL, &err);
    if (started) pthread_join(th, NULL);
    long n1 = 0, n2 = 0, n3 = 0;
    char *s1 = slurp(p1, &n1), *s2 = slurp(p2, &n2), *s3 = slurp(p3, &n3);
    tap_ok(!r1 && !r2 && !r3 && s1 && s2 && s3 && n1 > 1000 && n1 == n2 && n1 == n3 &&
               !memcmp(s1, s2, (size_t)n1) && !memcmp(s1, s3, (size_t)n1),
           "plots with and without a preload (same thread, concurrent) are identical: "
           "%ld / %ld / %ld bytes (rc %d %d %d)",
           n1, n2, n3, r1, r2, r3);
    /* the same plot through PLplot's own pngcairo device (the fallback):
     * the same pixels */
    char p4[600];
    snprintf(p4, sizeof p4, "%s/pngcairo.png", dir);
    setenv("SWINGOPT_PLOT_PNG_DEVICE", "pngcairo", 1);
    int r4 = so_plot_angles(p4, tabs, NULL, 2, NULL, &err);
    unsetenv("SWINGOPT_PLOT_PNG_DEVICE");
    rgb_image i1 = {0}, i4 = {0};
    long differ = -1, n4 = file_size(p4);
    if (!r4 && png_load(p1, &i1) && png_load(p4, &i4) && i1.w == i4.w && i1.h == i4.h) {
        differ = 0;
        for (size_t i = 0; i < (size_t)i1.w * i1.h * 3; i++) differ += i1.px[i] != i4.px[i];
    }
    tap_ok(differ == 0 && n4 > 1000 && n4 != n1,
           "pngcairo fallback: the same %dx%d pixels (%ld bytes differ), another encoding "
           "(%ld against %ld bytes)", i1.w, i1.h, differ, n4, n1);
    free(i1.px);
    free(i4.px);
    tap_ok(count_temp_files(dir) == 0, "no temporary files left");
    free(s1);
    free(s2);
    free(s3);
    so_motion_free(a);
    so_motion_free(b);
    scratch_remove(dir);
    return tap_done();
}
