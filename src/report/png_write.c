/* PNG output for plots that PLplot draws with cairo into our own page.
 *
 * Why not let PLplot's pngcairo device write the file: cairo's PNG writer
 * uses libpng's defaults, which try all five row filters on every row and
 * deflate at level 6.  On a 1000 x 1200 plot that costs ~30 ms, more than
 * the whole passive search.  A plot is mostly flat colour, where the
 * filters gain little: no filter and deflate level 3 (the passive overlay:
 * 106 kB with cairo's settings, 116 kB with these).
 *
 * Even so, deflate is two thirds of a figure's cost (102 M of 146 M
 * instructions for the passive overlay), and every zlib setting costs about
 * the same here (levels 1 to 3, the Sub and Up filters, Z_RLE, Z_FILTERED:
 * 18-22 ms each on this machine; what they share is the per-byte work:
 * reading the window, Adler-32, Huffman-coding the output).  So the page is
 * compressed in two halves at once, as pigz does (M. Adler, pigz.c):
 * the top half as a raw deflate stream ended by a sync flush (an empty
 * stored block, so it ends on a byte boundary and is not the final block),
 * the bottom half primed with the 32 kB of rows before it as its
 * dictionary (so it finds the same matches across the seam) and finished;
 * the two, between the zlib header and the Adler-32 of all rows (combined
 * with adler32_combine), are one valid zlib stream (RFC 1950, RFC 1951
 * 3.2.3 and 3.2.4: blocks may be of any type in any order, only the last
 * has BFINAL set).  The split is fixed by the page's size, never by the
 * number of cores, so the file's bytes do not depend on the machine; the
 * decoded pixels are those of a single stream.  The file (signature, IHDR,
 * one IDAT, IEND: PNG specification, 2nd ed., W3C 2003, sections 5 and
 * 11.2) is written here, so the program no longer links libpng. */
#include "png_write.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#define PNG_LEVEL 3
#define WINDOW 32768u
/* pages of less raw data than this are compressed as one part */
#define SPLIT_MIN ((size_t)1 << 18)

/* One row of native-endian 0xXXRRGGBB words as filter byte 0 (None) and the
 * bytes R G B. */
static void raw_row(const unsigned char *src, int w, unsigned char *dst)
{
    dst[0] = 0;
    dst++;
    for (int x = 0; x < w; x++) {
        uint32_t px;
        memcpy(&px, src + 4 * (size_t)x, 4);
        dst[3 * x] = (unsigned char)(px >> 16);
        dst[3 * x + 1] = (unsigned char)(px >> 8);
        dst[3 * x + 2] = (unsigned char)px;
    }
}

/* Rows [r0, r1) of the page as one piece of the zlib stream's body. */
typedef struct part {
    const unsigned char *page;
    int w, stride, r0, r1, last;
    unsigned char *out; /* the deflate data */
    size_t nout;
    uLong adler;        /* of the part's rows alone */
    size_t nraw;
    int zerr;           /* 0, or the zlib code that failed */
} part;

/* Rows are made and fed to deflate this many at a time, into a buffer
 * that stays in the cache (48 kB for a 1000-pixel page): a buffer of a
 * whole half (1.8 MB) cost a page fault every 4 kB and its traffic.
 * zlib copies its input into its own window, and with Z_NO_FLUSH the
 * stream it writes does not depend on how the input was cut. */
#define CHUNK_ROWS 16

static void *compress_part(void *arg)
{
    part *p = arg;
    const size_t rowlen = 3 * (size_t)p->w + 1;
    /* the rows before r0 that fill the dictionary */
    const int rd = (int)((WINDOW + rowlen - 1) / rowlen);
    const int d0 = p->r0 > rd ? p->r0 - rd : 0;
    const int nbuf = p->r0 - d0 > CHUNK_ROWS ? p->r0 - d0 : CHUNK_ROWS;
    unsigned char *raw = malloc(rowlen * (size_t)nbuf);
    z_stream z;
    memset(&z, 0, sizeof z);
    p->zerr = raw ? deflateInit2(&z, PNG_LEVEL, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) : Z_MEM_ERROR;
    if (p->zerr) {
        free(raw);
        return NULL;
    }
    p->nraw = rowlen * (size_t)(p->r1 - p->r0);
    if (p->r0 > d0) {
        for (int r = d0; r < p->r0; r++)
            raw_row(p->page + (size_t)r * (size_t)p->stride, p->w, raw + rowlen * (size_t)(r - d0));
        const size_t nd = rowlen * (size_t)(p->r0 - d0), take = nd < WINDOW ? nd : WINDOW;
        p->zerr = deflateSetDictionary(&z, raw + nd - take, (uInt)take);
    }
    /* deflateBound holds for Z_FINISH; a sync flush adds its 5 bytes */
    const size_t cap = p->zerr ? 0 : deflateBound(&z, (uLong)p->nraw) + 16;
    p->out = cap ? malloc(cap) : NULL;
    if (!p->zerr && !p->out) p->zerr = Z_MEM_ERROR;
    if (!p->zerr) {
        z.next_out = p->out;
        z.avail_out = (uInt)cap;
        uLong adler = adler32(0L, Z_NULL, 0);
        for (int r = p->r0; r < p->r1 && !p->zerr; r += CHUNK_ROWS) {
            const int n = p->r1 - r < CHUNK_ROWS ? p->r1 - r : CHUNK_ROWS;
            for (int k = 0; k < n; k++)
                raw_row(p->page + (size_t)(r + k) * (size_t)p->stride, p->w, raw + rowlen * (size_t)k);
            const int end = r + n == p->r1;
            const int flush = !end ? Z_NO_FLUSH : p->last ? Z_FINISH : Z_SYNC_FLUSH;
            z.next_in = raw;
            z.avail_in = (uInt)(rowlen * (size_t)n);
            adler = adler32(adler, raw, z.avail_in);
            const int zr = deflate(&z, flush);
            const int ok = end && p->last ? zr == Z_STREAM_END : zr == Z_OK && z.avail_in == 0;
            if (!ok) p->zerr = zr ? zr : Z_BUF_ERROR;
        }
        p->nout = cap - z.avail_out;
        p->adler = adler;
    }
    deflateEnd(&z);
    free(raw);
    return NULL;
}

static void put32(unsigned char *b, uint32_t v)
{
    b[0] = (unsigned char)(v >> 24);
    b[1] = (unsigned char)(v >> 16);
    b[2] = (unsigned char)(v >> 8);
    b[3] = (unsigned char)v;
}

/* A chunk: length, type, data (the n bytes of d, then those of d2), CRC
 * over type and data. */
static int put_chunk(FILE *f, const char *type, const unsigned char *d, size_t n,
                     const unsigned char *d2, size_t n2)
{
    unsigned char len[4], crc[4];
    put32(len, (uint32_t)(n + n2));
    uLong c = crc32(0L, Z_NULL, 0);
    c = crc32(c, (const unsigned char *)type, 4);
    if (n) c = crc32(c, d, (uInt)n);
    if (n2) c = crc32(c, d2, (uInt)n2);
    put32(crc, (uint32_t)c);
    return fwrite(len, 1, 4, f) == 4 && fwrite(type, 1, 4, f) == 4 && (!n || fwrite(d, 1, n, f) == n) &&
           (!n2 || fwrite(d2, 1, n2, f) == n2) && fwrite(crc, 1, 4, f) == 4;
}

/* The zlib stream's parts concatenated: the two-byte header (RFC 1950:
 * deflate, 32 kB window, the FLEVEL zlib writes for levels 2 to 5), the
 * parts, the big-endian Adler-32 of all rows. */
static unsigned char *zlib_stream(part *p, int np, size_t *n)
{
    size_t total = 2 + 4;
    for (int k = 0; k < np; k++) total += p[k].nout;
    unsigned char *s = malloc(total);
    if (!s) return NULL;
    s[0] = 0x78;
    s[1] = 0x5e;
    size_t at = 2;
    uLong a = p[0].adler;
    for (int k = 0; k < np; k++) {
        memcpy(s + at, p[k].out, p[k].nout);
        at += p[k].nout;
        if (k) a = adler32_combine(a, p[k].adler, (z_off_t)p[k].nraw);
    }
    put32(s + at, (uint32_t)a);
    *n = total;
    return s;
}

static int write_file(FILE *f, int w, int h, const unsigned char *z, size_t nz)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char ihdr[13];
    put32(ihdr, (uint32_t)w);
    put32(ihdr + 4, (uint32_t)h);
    ihdr[8] = 8;  /* bits per sample */
    ihdr[9] = 2;  /* colour type: RGB */
    ihdr[10] = 0; /* deflate */
    ihdr[11] = 0; /* adaptive filtering (every row: None) */
    ihdr[12] = 0; /* not interlaced */
    return fwrite(sig, 1, 8, f) == 8 && put_chunk(f, "IHDR", ihdr, 13, NULL, 0) &&
           put_chunk(f, "IDAT", z, nz, NULL, 0) && put_chunk(f, "IEND", NULL, 0, NULL, 0);
}

int so_png_write_xrgb32(const char *file, const char *name, const unsigned char *page,
                        int w, int h, int stride, so_error *err)
{
    if (!name) name = file;
    if (w <= 0 || h <= 0 || stride < 4 * w || !page)
        return so_error_set(err, SO_EINPUT, "%s: no image to write (%dx%d pixels, %d bytes per row)",
                            name, w, h, stride);
    /* PNG allows 2^31 - 1 pixels a side; zlib's counters here 4 GB */
    if ((3 * (size_t)w + 1) * (size_t)h > 0xffff0000u)
        return so_error_set(err, SO_EINPUT, "%s: %dx%d pixels is too large for the PNG writer", name, w, h);
    const int np = (3 * (size_t)w + 1) * (size_t)h >= SPLIT_MIN && h >= 2 ? 2 : 1;
    part p[2];
    memset(p, 0, sizeof p);
    for (int k = 0; k < np; k++) {
        p[k].page = page;
        p[k].w = w;
        p[k].stride = stride;
        p[k].r0 = k * (h / np);
        p[k].r1 = k == np - 1 ? h : (k + 1) * (h / np);
        p[k].last = k == np - 1;
    }
    /* the top half in a thread, the bottom one here; one after the other
     * when no thread can be had (the same bytes) */
    pthread_t th;
    const int threaded = np == 2 && pthread_create(&th, NULL, compress_part, &p[0]) == 0;
    if (np == 2 && !threaded) compress_part(&p[0]);
    compress_part(&p[np - 1]);
    if (threaded) pthread_join(th, NULL);

    int rc = SO_OK;
    size_t nz = 0;
    unsigned char *z = NULL;
    for (int k = 0; k < np && !rc; k++)
        if (p[k].zerr)
            rc = p[k].zerr == Z_MEM_ERROR ? so_error_set(err, SO_EENV, "%s: out of memory for the PNG writer", name)
                                          : so_error_set(err, SO_EINPUT, "%s: writing PNG failed: zlib error %d",
                                                         name, p[k].zerr);
    if (!rc && !(z = zlib_stream(p, np, &nz)))
        rc = so_error_set(err, SO_EENV, "%s: out of memory for the PNG writer", name);
    for (int k = 0; k < np; k++) free(p[k].out);
    if (rc) return rc;

    FILE *f = fopen(file, "wb");
    if (!f) {
        int x = errno;
        free(z);
        return so_error_set(err, so_errno_status(x), "%s: cannot write: %s", name, strerror(x));
    }
    errno = 0;
    int x = write_file(f, w, h, z, nz) ? 0 : (errno ? errno : EIO);
    free(z);
    if (fflush(f) != 0 && !x) x = errno;
    if (fclose(f) != 0 && !x) x = errno;
    if (x) return so_error_set(err, so_errno_status(x), "%s: cannot write: %s", name, strerror(x));
    return SO_OK;
}
