/* Helpers for the report tests: PNG header and (with libpng) pixels; the
 * file helpers are in ../files.h. */
#ifndef SWINGOPT_TEST_REPORT_UTIL_H
#define SWINGOPT_TEST_REPORT_UTIL_H

#include "../files.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef HAVE_LIBPNG
#include <png.h>
#endif

static inline uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* 1 if path starts with the PNG signature and an IHDR chunk; width and
 * height from the IHDR. */
static inline int png_header(const char *path, unsigned *w, unsigned *h)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char b[24];
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    size_t got = fread(b, 1, sizeof b, fp);
    fclose(fp);
    if (got != sizeof b || memcmp(b, sig, 8) || be32(b + 8) != 13 || memcmp(b + 12, "IHDR", 4))
        return 0;
    *w = be32(b + 16);
    *h = be32(b + 20);
    return 1;
}

typedef struct rgb_image {
    int w, h;
    unsigned char *px;   /* w*h*3 */
} rgb_image;

#ifdef HAVE_LIBPNG
/* Decode a PNG to 8-bit RGB (alpha composited on white). */
static inline int png_load(const char *path, rgb_image *img)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path)) return 0;
    pi.format = PNG_FORMAT_RGB;
    img->w = (int)pi.width;
    img->h = (int)pi.height;
    img->px = malloc(PNG_IMAGE_SIZE(pi));
    png_color white = {255, 255, 255};
    if (!img->px || !png_image_finish_read(&pi, &white, img->px, 0, NULL)) {
        free(img->px);
        img->px = NULL;
        png_image_free(&pi);
        return 0;
    }
    return 1;
}
#endif

static inline const unsigned char *pixel(const rgb_image *img, int x, int y)
{
    return img->px + 3 * ((size_t)y * (size_t)img->w + (size_t)x);
}

/* Pixels within tol (per channel) of colour (r,g,b); their centroid and
 * the correlation of x with y. */
typedef struct colour_stats {
    long count;
    double mx, my, corr;
    int xmin, xmax, ymin, ymax;
} colour_stats;

/* s's centroid and correlation from the sums of x, y, x^2, y^2, xy over
 * its s->count points. */
static inline void stats_end(colour_stats *s, double sx, double sy, double sxx, double syy, double sxy)
{
    if (s->count < 2) return;
    double n = (double)s->count;
    s->mx = sx / n;
    s->my = sy / n;
    double vx = sxx / n - s->mx * s->mx, vy = syy / n - s->my * s->my;
    double cxy = sxy / n - s->mx * s->my;
    s->corr = vx > 0 && vy > 0 ? cxy / sqrt(vx * vy) : 0;
}

static inline colour_stats colour_scan(const rgb_image *img, int r, int g, int b, int tol)
{
    colour_stats s = {0, 0, 0, 0, img->w, -1, img->h, -1};
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int y = 0; y < img->h; y++)
        for (int x = 0; x < img->w; x++) {
            const unsigned char *p = pixel(img, x, y);
            if (abs(p[0] - r) > tol || abs(p[1] - g) > tol || abs(p[2] - b) > tol) continue;
            s.count++;
            sx += x; sy += y; sxx += (double)x * x; syy += (double)y * y; sxy += (double)x * y;
            if (x < s.xmin) s.xmin = x;
            if (x > s.xmax) s.xmax = x;
            if (y < s.ymin) s.ymin = y;
            if (y > s.ymax) s.ymax = y;
        }
    stats_end(&s, sx, sy, sxx, syy, sxy);
    return s;
}


/* The vertices of an SVG's polylines of stroke colour hex ("#0072B2"), as
 * colour_scan does for pixels: in the page's coordinates with y down
 * (PLplot's SVG device draws y up in a group flipped by
 * matrix(1 0 0 -1 0 H), H the viewBox height).  count 0 when there is no
 * such line; h gets the page height (points). */
static inline colour_stats svg_scan(const char *svg, const char *hex, double *h)
{
    colour_stats s = {0, 0, 0, 0, 1 << 30, -1, 1 << 30, -1};
    double vw = 0, vh = 0, flip = 0;
    const char *vb = svg ? strstr(svg, "viewBox=\"") : NULL;
    if (!vb || sscanf(vb, "viewBox=\"0 0 %lf %lf\"", &vw, &vh) != 2) return s;
    const char *tr = strstr(svg, "transform=\"matrix(1 0 0 -1 0 ");
    if (tr) flip = strtod(tr + strlen("transform=\"matrix(1 0 0 -1 0 "), NULL);
    if (h) *h = vh;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    char want[32];
    snprintf(want, sizeof want, "stroke=\"%s\"", hex);
    for (const char *p = strstr(svg, "<polyline"); p; p = strstr(p + 1, "<polyline")) {
        const char *end = strstr(p, "/>");
        const char *st = strstr(p, want), *pts = strstr(p, "points=\"");
        if (!end || !st || st > end || !pts || pts > end) continue;
        for (const char *q = pts + 8; *q && *q != '"';) {
            char *e1, *e2;
            double x = strtod(q, &e1);
            if (e1 == q || *e1 != ',') break;
            double y = strtod(e1 + 1, &e2);
            if (e2 == e1 + 1) break;
            if (flip > 0) y = flip - y;
            s.count++;
            sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
            if (x < s.xmin) s.xmin = (int)x;
            if (x > s.xmax) s.xmax = (int)x;
            if (y < s.ymin) s.ymin = (int)y;
            if (y > s.ymax) s.ymax = (int)y;
            q = e2;
            while (*q == ' ') q++;
        }
    }
    stats_end(&s, sx, sy, sxx, syy, sxy);
    return s;
}

#endif
