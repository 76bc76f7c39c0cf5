/* Writing motion files: SIMM motion file, OpenSim storage (.sto) and
 * headerless .dat.
 *
 * Both are written through so_file_open/so_file_commit (temporary file,
 * then rename), so a failed write never leaves a partial file behind.
 * SIMM wants angles in degrees: a table held in radians has its angle
 * columns (so_label_is_angle) converted on the way out.  OpenSim's header
 * says the unit (inDegrees), so there the values are written as stored.  Numbers use %.10g,
 * ten significant digits, enough that a round trip changes a value by at
 * most 5e-10 relative. */
#include "swingopt/motion.h"
#include "swingopt/swing.h"

#include <stdint.h>
#include <stdlib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NUM_FMT "%.10g"

static double out_scale(const so_motion *mo, int c)
{
    return (!mo->in_degrees && c > 0 && so_label_is_angle(mo->label[c])) ? 180.0 / M_PI : 1.0;
}

/* x as printf's "%.10g" writes it, into b (32 bytes); returns the length.
 *
 * First in double: y = |x| 10^k below (10^k exact for k <= 22) is
 * rounded once, so its error is below half an ulp of 10^10, 1e-6; when
 * y's fraction is more than 1e-5 from a half, its nearest integer is the
 * ten digits.  Otherwise (about one value in 50,000) exact integer
 * arithmetic decides, so no case is left to printf: with
 * x = m 2^e (m < 2^53) and k = 9 - X where X = floor(log10 |x|), the ten
 * significant digits are the integer part of y = |x| 10^k = m 5^k
 * 2^(e+k), rounded as printf rounds the exact binary value in the default
 * rounding mode (C11 7.21.6.1p13 leaves the last digit to the current
 * rounding mode; glibc rounds to nearest, an exact half to even).  For
 * 1e-15 <= |x| < 1e10, 0 <= k <= 24, m 5^k < 2^53 5^24 < 2^109 fits an
 * unsigned 128-bit integer, and y's fraction is its low -(e+k) <= 79 bits;
 * for 1e10 <= |x| < 1e15, y = m / (5^-k 2^(-k-e)) by one 128-bit division.
 * X is estimated from the binary exponent (floor((e2-1) log10 2), at most
 * one too small) and corrected from the size of y.  Zero, non-finite and
 * magnitudes outside [1e-15, 1e15) go to snprintf (only zero in practice,
 * written here).  At a million rows of 25 columns this is about 20 times
 * cheaper than snprintf (tests/motion/test_motion_io.c compares it with
 * printf on random, tie and boundary values). */
__extension__ typedef unsigned __int128 u128;

static int fmt_g10(char *b, double x)
{
    static const uint64_t p5[25] = {
        1ULL, 5ULL, 25ULL, 125ULL, 625ULL, 3125ULL, 15625ULL, 78125ULL, 390625ULL, 1953125ULL,
        9765625ULL, 48828125ULL, 244140625ULL, 1220703125ULL, 6103515625ULL, 30517578125ULL,
        152587890625ULL, 762939453125ULL, 3814697265625ULL, 19073486328125ULL, 95367431640625ULL,
        476837158203125ULL, 2384185791015625ULL, 11920928955078125ULL, 59604644775390625ULL};
    static const double p10[38] = {1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6,
                                   1e-5,  1e-4,  1e-3,  1e-2,  1e-1,  1e0,   1e1,  1e2,  1e3,  1e4,
                                   1e5,   1e6,   1e7,   1e8,   1e9,   1e10,  1e11, 1e12, 1e13, 1e14,
                                   1e15,  1e16,  1e17,  1e18,  1e19,  1e20,  1e21, 1e22};
    static const char d2[200 + 1] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                    "8081828384858687888990919293949596979899";
    if (x == 0.0) {
        if (signbit(x)) {
            memcpy(b, "-0", 3);
            return 2;
        }
        memcpy(b, "0", 2);
        return 1;
    }
    double ax = fabs(x);
    if (!isfinite(x) || ax < 1e-15 || ax >= 1e15) return snprintf(b, 32, NUM_FMT, x);
    uint64_t bits;
    memcpy(&bits, &ax, sizeof bits);
    int ef = (int)(bits >> 52);                     /* normal: 1e-15 > 2^-1022 */
    uint64_t m = (bits & ((1ULL << 52) - 1)) | (1ULL << 52);
    int e = ef - 1075;                              /* ax = m 2^e */
    int X = ((ef - 1023) * 78913) >> 18;            /* floor((e2-1) log10 2), e2-1 = ef-1023 */
    if (ax >= p10[X + 16]) X++;                     /* mostly exact now; checked below */
    uint64_t fl;
    int up;
    for (;;) {
        int k = 9 - X;
        if (k > 24 || k < -5) return snprintf(b, 32, NUM_FMT, x);  /* not reached */
        if (k <= 22) {
            /* y in double: 10^k exact, one rounding, |error| < 2^-53 y
             * < 1.2e-6; trusted where the fraction is 1e-5 from a half */
            double y = k >= 0 ? ax * p10[k + 15] : ax / p10[k + 15];
            if (y >= 1e9 && y < 1e10) {
                uint64_t f = (uint64_t)y;           /* floor: y > 0 */
                double r = y - (double)f;           /* exact */
                if (fabs(r - 0.5) > 1e-5) {
                    fl = f;
                    up = r > 0.5;
                    break;
                }
            }
        }
        if (k >= 0) {
            u128 A = (u128)m * p5[k];
            int s = -(e + k);                       /* y = A 2^-s, s <= 80 */
            if (s <= 0) {
                fl = (uint64_t)(A << -s);           /* y < 10^11 here: an integer */
                up = 0;
            } else {
                u128 frac = A & (((u128)1 << s) - 1);
                u128 half = (u128)1 << (s - 1);
                fl = (uint64_t)(A >> s);
                up = frac > half || (frac == half && (fl & 1));
            }
        } else {
            uint64_t D = p5[-k] << (-k - e);        /* 4 <= -k-e <= 24: D < 2^37 */
            fl = m / D;
            uint64_t r2 = 2 * (m % D);
            up = r2 > D || (r2 == D && (fl & 1));
        }
        if (fl >= 10000000000ULL) X++;             /* estimate one too small */
        else if (fl < 1000000000ULL) X--;           /* (cannot happen twice) */
        else break;
    }
    uint64_t d = fl + (uint64_t)up;
    if (d == 10000000000ULL) {                      /* rounded up to 10^10 */
        d = 1000000000ULL;
        X++;
    }
    /* the ten digits, then copies of fixed size (from a zero-padded
     * buffer; b has room) instead of loops of variable length */
    char dig[32];
    memset(dig + 10, '0', sizeof dig - 10);
    for (int i = 8; i >= 0; i -= 2, d /= 100) memcpy(dig + i, d2 + 2 * (d % 100), 2);
    int nd = 10;
    while (nd > 1 && dig[nd - 1] == '0') nd--;
    char *p = b;
    if (x < 0) *p++ = '-';
    int n;
    if (X < -4 || X >= 10) {
        p[0] = dig[0];
        p[1] = '.';
        memcpy(p + 2, dig + 1, 9);
        n = nd > 1 ? nd + 1 : 1;
        int ex = X < 0 ? -X : X;
        p[n++] = 'e';
        p[n++] = X < 0 ? '-' : '+';
        p[n++] = (char)('0' + ex / 10);
        p[n++] = (char)('0' + ex % 10);
    } else if (X >= 0) {
        memcpy(p, dig, 10);
        p[X + 1] = '.';
        memcpy(p + X + 2, dig + X + 1, 10);
        n = nd > X + 1 ? nd + 1 : X + 1;
    } else {
        memcpy(p, "0.000", 5);
        memcpy(p + 1 - X, dig, 10);     /* after -X-1 zeros */
        n = 1 - X + nd;
    }
    n += (int)(p - b);
    b[n] = '\0';
    return n;
}

/* The rows, formatted into a 64 KiB buffer handed to fwrite whole (stdio
 * passes a block of its buffer's size or more straight to write(2), so
 * the bytes are copied once); each column's scale to degrees is looked up
 * once, not per value (the same product, so the same bits). */
static void write_rows(FILE *fp, const so_motion *mo, int to_degrees)
{
    enum { BUF = 1 << 16 };
    char *line = malloc(BUF);
    double *scale = malloc((size_t)mo->ncol * sizeof *scale);
    char small[4096];
    size_t cap = BUF;
    if (!line || !scale) {      /* keep going with a small buffer */
        free(line);
        line = small;
        cap = sizeof small;
    }
    size_t len = 0;
    for (int c = 0; c < mo->ncol; c++) {
        double s = to_degrees ? out_scale(mo, c) : 1.0;
        if (scale) scale[c] = s;
    }
    for (int r = 0; r < mo->nrow; r++) {
        const double *row = mo->v + (size_t)r * (size_t)mo->ncol;
        for (int c = 0; c < mo->ncol; c++) {
            double x = row[c] * (scale ? scale[c] : (to_degrees ? out_scale(mo, c) : 1.0));
            if (x == 0.0) x = 0.0; /* no "-0" */
            if (len > cap - 40) {
                fwrite(line, 1, len, fp);
                len = 0;
            }
            if (c) line[len++] = '\t';
            len += (size_t)fmt_g10(line + len, x);
        }
        line[len++] = '\n';
    }
    fwrite(line, 1, len, fp);
    if (line != small) free(line);
    free(scale);
}

static int check_table(const char *path, const so_motion *mo, so_error *err)
{
    if (!mo || mo->ncol < 1 || mo->nrow < 1)
        return so_error_set(err, SO_EINPUT, "%s: nothing to write (empty table)", path);
    for (int c = 0; c < mo->ncol; c++)
        if (!mo->label[c] || !mo->label[c][0] || strpbrk(mo->label[c], " \t\n"))
            return so_error_set(err, SO_EINPUT, "%s: column %d has an empty label or one "
                                "with white space", path, c + 1);
    for (size_t i = 0; i < (size_t)mo->nrow * (size_t)mo->ncol; i++)
        if (!isfinite(mo->v[i]))
            return so_error_set(err, SO_ENUMERIC, "%s: row %zu, column '%s' is not finite",
                                path, i / (size_t)mo->ncol + 1,
                                mo->label[i % (size_t)mo->ncol]);
    return SO_OK;
}

so_motion_format so_write_format(const char *path, const so_write_opts *o)
{
    if (o && o->format != SO_FMT_AUTO) return o->format;
    size_t n = strlen(path);
    return n > 4 && !strcmp(path + n - 4, ".sto") ? SO_FMT_OPENSIM : SO_FMT_SIMM;
}

static void table_name(const char *path, const so_motion *mo, char *name, size_t n)
{
    if (mo->name[0]) {
        snprintf(name, n, "%s", mo->name);
    } else {
        const char *b = strrchr(path, '/');
        snprintf(name, n, "%s", b ? b + 1 : path);
        char *dot = strrchr(name, '.');
        if (dot && dot != name) *dot = '\0';
    }
    for (char *p = name; *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
}

/* OpenSim's storage v1 (Storage::writeHeader, writeDescription,
 * writeColumnLabels in opensim-core OpenSim/Common/Storage.cpp): the name
 * on the first line, version=1, nRows, nColumns (time included),
 * inDegrees, endheader, then tab-separated labels and rows.  A name that
 * is empty or looks like a header keyword would be misread; it is written
 * as it is otherwise. */
static int write_opensim(const char *path, const so_motion *mo, char side, so_error *err)
{
    int names3d = so_motion_uses_3d_names(mo);
    char (*lab)[SO_NAME_LEN + 80] = calloc((size_t)mo->ncol, sizeof *lab);
    if (!lab) return so_error_set(err, SO_EENV, "out of memory");
    for (int c = 0; c < mo->ncol; c++) {
        if (so_opensim_label(mo->label[c], side, names3d, lab[c], sizeof lab[c])) {
            free(lab);
            return so_error_set(err, SO_EINPUT, "%s: column label '%.60s...' too long", path,
                                mo->label[c]);
        }
        for (int k = 0; k < c; k++)
            if (!strcmp(lab[k], lab[c])) {
                int rc = so_error_set(err, SO_EINPUT, "%s: columns '%s' and '%s' would both "
                                      "be named '%s' in OpenSim's naming", path,
                                      mo->label[k], mo->label[c], lab[c]);
                free(lab);
                return rc;
            }
    }
    so_outfile of;
    int rc = so_file_open(&of, path, err);
    if (rc) { free(lab); return rc; }
    FILE *fp = of.fp;
    char name[256];
    table_name(path, mo, name, sizeof name);
    if (!name[0] || strchr(name, '=') || !strncmp(name, "endheader", 9))
        snprintf(name, sizeof name, "swingopt results");
    fprintf(fp, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=%s\nendheader\n", name,
            mo->nrow, mo->ncol, mo->in_degrees ? "yes" : "no");
    for (int c = 0; c < mo->ncol; c++) fprintf(fp, c ? "\t%s" : "%s", lab[c]);
    fputc('\n', fp);
    free(lab);
    write_rows(fp, mo, 0); /* as stored: the header says the unit */
    return so_file_commit(&of, err);
}

int so_motion_write_simm(const char *path, const so_motion *mo, so_error *err)
{
    return so_motion_write(path, mo, NULL, err);
}

int so_motion_write(const char *path, const so_motion *mo, const so_write_opts *o,
                    so_error *err)
{
    int rc = check_table(path, mo, err);
    if (rc) return rc;
    so_motion_format f = so_write_format(path, o);
    char side = o && o->side ? o->side : 'r';
    if (f == SO_FMT_OPENSIM) return write_opensim(path, mo, side, err);
    if (f != SO_FMT_SIMM)
        return so_error_set(err, SO_EINPUT, "%s: can write SIMM or OpenSim motion files only",
                            path);
    so_outfile of;
    rc = so_file_open(&of, path, err);
    if (rc) return rc;
    FILE *fp = of.fp;
    char name[256];
    table_name(path, mo, name, sizeof name);
    fprintf(fp, "name %s\n", name);
    fprintf(fp, "datacolumns %d\n", mo->ncol);
    fprintf(fp, "datarows %d\n", mo->nrow);
    fprintf(fp, "range " NUM_FMT " " NUM_FMT "\n", so_motion_get(mo, 0, 0),
            so_motion_get(mo, mo->nrow - 1, 0));
    fprintf(fp, "endheader\n");
    for (int c = 0; c < mo->ncol; c++)
        fprintf(fp, c ? "\t%s" : "%s", mo->label[c]);
    fputc('\n', fp);
    write_rows(fp, mo, 1);
    return so_file_commit(&of, err);
}

int so_motion_write_dat(const char *path, const so_motion *mo, so_error *err)
{
    int rc = check_table(path, mo, err);
    if (rc) return rc;
    so_outfile of;
    rc = so_file_open(&of, path, err);
    if (rc) return rc;
    write_rows(of.fp, mo, 1);
    return so_file_commit(&of, err);
}
