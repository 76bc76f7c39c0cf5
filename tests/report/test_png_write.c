/* The PNG writer behind every PNG plot (src/report/png_write.c) and the
 * plot start-up preload: exact pixel round trips through libpng's own
 * decoder and zlib's inflate (odd sizes, padded rows, the ignored top
 * byte; noise, plot-like pages, bytes skewed enough to need the Huffman
 * length limit, rows longer than the deflate window), errors without
 * output, a preload that leaves the next plot byte for byte as it would
 * have been, and the two halves coded at once forming one zlib stream in
 * which the bottom half matches the row above it. */
#include "../tap.h"
#include "report_util.h"

#include "report/png_write.h"
#include "swingopt/motion.h"
#include "swingopt/plot.h"

#include <png.h>
#include <pthread.h>
#include <zlib.h>

/* The filtered rows (filter byte 0, R G B) of a page. */
static unsigned char *rows_of(const unsigned char *page, int w, int h, int stride)
{
    const size_t rowlen = 3 * (size_t)w + 1;
    unsigned char *raw = malloc(rowlen * (size_t)h);
    for (int r = 0; raw && r < h; r++) {
        unsigned char *d = raw + rowlen * (size_t)r;
        d[0] = 0;
        for (int c = 0; c < w; c++) {
            uint32_t word;
            memcpy(&word, page + (size_t)r * stride + 4 * (size_t)c, 4);
            d[1 + 3 * c] = (unsigned char)(word >> 16);
            d[2 + 3 * c] = (unsigned char)(word >> 8);
            d[3 + 3 * c] = (unsigned char)word;
        }
    }
    return raw;
}

/* The file's chunks in order (their types, at most 15, in types), and
 * whether its one IDAT inflates with zlib (which checks the Adler-32) to
 * exactly the n bytes raw.  Returns the IDAT's length, or -1. */
static long idat_check(const char *path, const unsigned char *raw, size_t n, char *types, int *inflated)
{
    long len = 0, idat = -1;
    unsigned char *f = (unsigned char *)slurp(path, &len);
    int k = 0;
    *inflated = 0;
    types[0] = '\0';
    for (long q = 8; f && q + 12 <= len && k < 15; q += 12 + (long)be32(f + q), k++) {
        memcpy(types + 5 * k, f + q + 4, 4);
        types[5 * k + 4] = ' ';
        types[5 * k + 5] = '\0';
        if (!memcmp(f + q + 4, "IDAT", 4) && q + 12 + (long)be32(f + q) <= len) {
            idat = (long)be32(f + q);
            unsigned char *back = malloc(n + 1);
            uLongf nb = n + 1;
            *inflated = back && uncompress(back, &nb, f + q + 8, (uLong)idat) == Z_OK && nb == n &&
                        !memcmp(back, raw, n);
            free(back);
        }
    }
    free(f);
    return idat;
}

/* What a page holds: noise (nothing to match), a plot (flat colour,
 * lines across and down, runs longer than a match, small noisy patches
 * repeated along the rows like text), or bytes of Fibonacci frequencies (19 values, shuffled,
 * counts 1, 1, 2, 3, 5, ... 4181: a Huffman tree 18 deep, more than
 * deflate's 15 bits unless limited). */
enum { NOISE, PLOT, SKEWED };

static void fill(unsigned char *page, int w, int h, int stride, int kind, unsigned seed)
{
    enum { NFIB = 10945 }; /* F(1) + ... + F(19) */
    static unsigned char fib[NFIB];
    unsigned x = seed;
    if (kind == SKEWED) {
        int n = 0;
        for (int v = 0, a = 1, b = 1; v < 19; v++, b = a + b, a = b - a)
            for (int k = 0; k < a; k++) fib[n++] = (unsigned char)v;
        for (int i = NFIB - 1; i > 0; i--) {
            x = x * 1664525u + 1013904223u;
            const int j = (int)((x >> 8) % (unsigned)(i + 1));
            const unsigned char t = fib[i];
            fib[i] = fib[j];
            fib[j] = t;
        }
    }
    for (int i = 0, j = 0; i < stride * h; i++) { /* padding and top bytes random too */
        x = x * 1664525u + 1013904223u;
        page[i] = (unsigned char)(x >> 24);
        if (kind == SKEWED && (i & 3) != 3) page[i] = fib[j++ % NFIB];
    }
    if (kind != PLOT) return;
    for (int r = 0; r < h; r++)
        for (int c = 0; c < w; c++) {
            uint32_t word = 0xffffffu;
            if (r % 37 == 5) word = 0x0072b2u;                 /* a line across */
            if (c % 53 == 7 || c % 53 == 8) word = 0xc8c8c8u; /* two pixels down */
            if (r % 101 > 90 && c % 211 > 200) { /* a patch of noise, repeated along the row like text */
                const unsigned k = (unsigned)(r % 101) * 211u + (unsigned)(c % 211) + seed;
                word = (k * 2654435761u) >> 8;
            }
            word |= (uint32_t)page[(size_t)r * stride + 4 * (size_t)c + 3] << 24; /* the ignored byte */
            memcpy(page + (size_t)r * stride + 4 * (size_t)c, &word, 4);
        }
}

/* A w x h page filled as kind (only its first row if one_row, copied to
 * the others) and its filtered rows in *raw; NULL (a failed check) when
 * memory runs out. */
static unsigned char *page_and_rows(int w, int h, int stride, int kind, unsigned seed, int one_row,
                                    unsigned char **raw)
{
    unsigned char *page = malloc((size_t)stride * (size_t)h);
    *raw = NULL;
    if (page) {
        fill(page, w, one_row ? 1 : h, stride, kind, seed);
        for (int r = 1; one_row && r < h; r++) memcpy(page + (size_t)r * stride, page, (size_t)stride);
        *raw = rows_of(page, w, h, stride);
    }
    if (!page || !*raw) {
        tap_ok(0, "malloc");
        free(page);
        free(*raw);
        return NULL;
    }
    return page;
}

/* Round trip of a w x h page with stride - 4w bytes of padding per row:
 * decoded by libpng, and inflated by zlib to the filtered rows. */
static void round_trip(const char *dir, int w, int h, int pad, int kind, unsigned seed)
{
    static const char *const kinds[] = {"noise", "plot", "skewed bytes"};
    const int stride = 4 * w + pad;
    unsigned char *raw, *page = page_and_rows(w, h, stride, kind, seed, 0, &raw);
    if (!page) return;
    char path[512];
    snprintf(path, sizeof path, "%s/rt_%dx%d.png", dir, w, h);
    so_error err = {0};
    int rc = so_png_write_xrgb32(path, path, page, w, h, stride, &err);
    rgb_image img = {0};
    unsigned hw = 0, hh = 0;
    int ok = rc == SO_OK && png_header(path, &hw, &hh) && png_load(path, &img);
    long differ = -1;
    const size_t rowlen = 3 * (size_t)w + 1;
    if (ok && img.w == w && img.h == h) {
        differ = 0;
        for (int r = 0; r < h; r++)
            for (size_t i = 0; i < 3 * (size_t)w; i++) differ += img.px[3 * (size_t)w * r + i] != raw[rowlen * r + 1 + i];
    }
    char types[80];
    int inflated = 0;
    long idat = idat_check(path, raw, rowlen * (size_t)h, types, &inflated);
    tap_ok(ok && hw == (unsigned)w && hh == (unsigned)h && differ == 0 && inflated &&
               !strcmp(types, "IHDR IDAT IEND "),
           "%dx%d page of %s, %d bytes row padding: IHDR %ux%u, %ld of %ld bytes differ after decoding, "
           "chunks %s, the IDAT (%ld bytes for %zu) inflates to the rows: %s (rc %d '%s')",
           w, h, kinds[kind], pad, hw, hh, differ, 3L * w * h, types, idat, rowlen * (size_t)h,
           inflated ? "yes" : "no", rc, err.msg);
    free(img.px);
    free(page);
    free(raw);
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
    so_plot_preload();
    return NULL;
}

/* The page is coded in two halves at once (png_write.c), the bottom one
 * allowed to match the last row of the top one.  A page of one noisy row
 * repeated shows it: a single stream codes the noisy row once and
 * matches every later row against the one above; a bottom half that
 * could not see above its first row would code the noisy row again
 * (2 noisy rows' worth of bytes; a row matched costs ~1 %).  The file
 * must hold one IDAT that inflates, as one stream, to exactly the
 * filtered rows. */
static void halves(const char *dir)
{
    const int w = 4000, h = 24, stride = 4 * w; /* large enough to be split */
    const size_t rowlen = 3 * (size_t)w + 1;
    unsigned char *raw, *page = page_and_rows(w, h, stride, NOISE, 7u, 1, &raw);
    if (!page) return;
    char path[512];
    snprintf(path, sizeof path, "%s/halves.png", dir);
    so_error err = {0};
    int rc = so_png_write_xrgb32(path, NULL, page, w, h, stride, &err);
    char types[80];
    int inflated = 0;
    long idat = idat_check(path, raw, rowlen * h, types, &inflated);
    tap_ok(rc == SO_OK && !strcmp(types, "IHDR IDAT IEND ") && inflated && idat > (long)rowlen &&
               idat < (long)(1.5 * rowlen),
           "%dx%d page of one noisy row repeated: one IDAT of %ld bytes (one row: %zu), chunks %s, "
           "inflates to the %zu filtered row bytes: %s (rc %d '%s')",
           w, h, idat, rowlen, types, rowlen * h, inflated ? "yes" : "no", rc, err.msg);
    free(page);
    free(raw);
}

/* Code lengths: Fibonacci frequencies F(1) .. F(25) give a Huffman tree
 * 24 deep (a chain); limited to 15 bits the code must stay complete
 * (Kraft sum exactly 1), give every symbol a code, and never give a more
 * frequent symbol a longer one.  One symbol alone still gets a code of
 * one bit, with another. */
static void code_lengths(void)
{
    uint32_t f[30] = {0};
    unsigned char len[30];
    f[3] = f[4] = 1; /* symbols 3 .. 27: F(1) .. F(25) */
    for (int i = 5; i < 28; i++) f[i] = f[i - 1] + f[i - 2];
    const int free_depth = so_png_code_lengths(f, 30, 30, len);
    int chain = 1;
    double best = 0, cost = 0, total = 0;
    for (int i = 3; i < 28; i++) {
        chain &= len[i] == (i == 3 ? 24 : 28 - i);
        best += (double)f[i] * len[i];
        total += f[i];
    }
    const int deepest = so_png_code_lengths(f, 30, 15, len);
    uint64_t kraft = 0;
    int coded = 1, ordered = 1, unused = 0;
    for (int i = 0; i < 30; i++) {
        if (len[i]) kraft += (uint64_t)1 << (15 - len[i]);
        cost += (double)f[i] * len[i];
        if (f[i] && !len[i]) coded = 0;
        if (!f[i] && len[i]) unused++;
        for (int j = 0; j < 30; j++)
            if (f[i] && f[j] && f[i] > f[j] && len[i] > len[j]) ordered = 0;
    }
    tap_ok(free_depth == 24 && chain && deepest <= 15 && kraft == (uint64_t)1 << 15 && coded && ordered &&
               !unused && cost < 1.01 * best,
           "Fibonacci frequencies: %d bits deep unlimited (a chain: %s); limited: %d bits, Kraft sum %llu/32768, "
           "every symbol coded: %s, more frequent never longer: %s, unused coded: %d; %.4f bits a symbol "
           "against %.4f unlimited",
           free_depth, chain ? "yes" : "no", deepest, (unsigned long long)kraft, coded ? "yes" : "no",
           ordered ? "yes" : "no", unused, cost / total, best / total);
    uint32_t one[19] = {0};
    one[7] = 1000;
    const int d1 = so_png_code_lengths(one, 19, 7, len);
    int n1 = 0;
    for (int i = 0; i < 19; i++) n1 += len[i] == 1;
    tap_ok(d1 == 1 && len[7] == 1 && n1 == 2, "one symbol used: it and one other get 1-bit codes (%d codes of 1 bit)", n1);
}

int main(void)
{
    char dir[256];
    if (!scratch_dir(dir, sizeof dir, "png")) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }

    round_trip(dir, 1, 1, 0, NOISE, 1u);
    round_trip(dir, 37, 23, 12, NOISE, 2u);
    round_trip(dir, 640, 480, 0, NOISE, 3u);
    round_trip(dir, 2, 3, 4, PLOT, 4u);
    round_trip(dir, 1000, 1200, 0, PLOT, 5u);
    round_trip(dir, 1001, 999, 8, PLOT, 6u);
    round_trip(dir, 640, 480, 0, SKEWED, 7u);
    /* rows longer than deflate's 32 kB window: no match one row up */
    round_trip(dir, 11000, 30, 4, PLOT, 8u);
    halves(dir);
    code_lengths();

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
    so_plot_preload();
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
