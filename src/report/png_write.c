/* PNG output for plots that PLplot draws with cairo into our own page.
 *
 * Why not let PLplot's pngcairo device write the file: cairo's PNG writer
 * uses libpng's defaults, which try all five row filters on every row and
 * deflate at level 6.  On a 1000 x 1200 plot that costs ~30 ms, more than
 * the whole passive search.
 *
 * Why not zlib: every zlib setting (levels 1 to 3, Z_RLE, Z_FILTERED)
 * costs about 20 instructions per raw byte here, ~90 M for the passive
 * overlay's 3.6 MB of rows, half the process.  A plot is flat colour,
 * lines and a little text; nearly every byte repeats the pixel before it
 * or the pixel above it.  So the rows are deflated here (RFC 1951) by a
 * coder that tries exactly those two matches first, at distances 3 (one
 * RGB pixel back) and one row, comparing 8 bytes at a time; only where
 * neither gives 4 bytes does it look up the last place the same 4 bytes
 * were seen (one entry per hash, no chains, as the fastest LZ77 coders
 * do).  The symbols are coded in dynamic Huffman blocks of BLOCK_TOKENS
 * symbols.  On the 26 figures of the golden suite: 0.73-0.97 times the
 * bytes of zlib level 3 (passive overlay: 95 kB against 116 kB) in about
 * a quarter of its instructions.  zlib is still used for the checksums.
 *
 * The page is coded in two halves at once (as pigz does, M. Adler,
 * pigz.c): the top half ends with an empty stored block (a sync flush: it
 * ends on a byte boundary and is not the final block), the bottom half
 * may match the row above its first one (the decoder has it: it is the
 * top half's output).  The two, between the zlib header and the Adler-32
 * of all rows (combined with adler32_combine), are one valid zlib stream
 * (RFC 1950; RFC 1951 3.2.3: blocks may be of any type in any order, only
 * the last has BFINAL set).  The split is fixed by the page's size, never
 * by the number of cores, so the file's bytes do not depend on the
 * machine.  The file (signature, IHDR, one IDAT, IEND: PNG specification,
 * 2nd ed., W3C 2003, sections 5 and 11.2) is written here, so the program
 * does not link libpng. */
#include "png_write.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* pages of less raw data than this are coded as one part */
#define SPLIT_MIN ((size_t)1 << 18)
/* symbols per Huffman block */
#define BLOCK_TOKENS 16384
/* the longest match and the farthest distance deflate allows */
#define MAX_MATCH 258
#define MAX_DIST 32768
/* rows made and matched at a time */
#define CHUNK_ROWS 16
/* the table of 4-byte strings has 2^HASH_BITS entries */
#define HASH_BITS 14

/* A pixel 0xXXRRGGBB as the bytes R G B 0 in memory. */
static inline uint32_t rgb0(uint32_t px)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    return px << 8;
#else
    return __builtin_bswap32(px) >> 8; /* B << 16 | G << 8 | R */
#endif
}

/* One row of native-endian 0xXXRRGGBB words as filter byte 0 (None) and the
 * bytes R G B.  Each pixel is stored as 4 bytes (R G B 0), the next one
 * overwriting the 0: dst needs one byte to spare after the row. */
static void raw_row(const unsigned char *src, int w, unsigned char *dst)
{
    dst[0] = 0;
    dst++;
    int x = 0;
    for (; x + 4 <= w; x += 4, src += 16, dst += 12) {
        uint32_t px[4], v;
        memcpy(px, src, 16);
        v = rgb0(px[0]);
        memcpy(dst, &v, 4);
        v = rgb0(px[1]);
        memcpy(dst + 3, &v, 4);
        v = rgb0(px[2]);
        memcpy(dst + 6, &v, 4);
        v = rgb0(px[3]);
        memcpy(dst + 9, &v, 4);
    }
    for (; x < w; x++, src += 4, dst += 3) {
        uint32_t px, v;
        memcpy(&px, src, 4);
        v = rgb0(px);
        memcpy(dst, &v, 4);
    }
}

/* Adler-32 (RFC 1950 8.2) of n bytes after the value a.  With SSE2, 16
 * bytes at a time: over a block of k bytes b_0..b_{k-1}, s1 gains the sum
 * of the bytes and s2 gains k s1 + sum (k - j) b_j, which is
 * 16 sum_c (K - 1 - c) S_c + sum_c sum_i (16 - i) b_{16c+i} for the K
 * chunks of 16 (chunk sums S_c).  Blocks of 5536 bytes keep every lane
 * and both sums far from overflow before they are reduced. */
static uLong adler_update(uLong a, const unsigned char *b, size_t n)
{
#ifdef __SSE2__
    const uint32_t base = 65521;
    uint64_t s1 = a & 0xffff, s2 = a >> 16 & 0xffff;
    const __m128i zero = _mm_setzero_si128();
    const __m128i wlo = _mm_set_epi16(9, 10, 11, 12, 13, 14, 15, 16), whi = _mm_set_epi16(1, 2, 3, 4, 5, 6, 7, 8);
    while (n >= 16) {
        const size_t k = n < 5536 ? n & ~(size_t)15 : 5536;
        __m128i v1 = zero, vp = zero, v2 = zero;
        for (size_t c = 0; c < k; c += 16) {
            const __m128i v = _mm_loadu_si128((const __m128i *)(const void *)(b + c));
            vp = _mm_add_epi64(vp, v1);
            v1 = _mm_add_epi64(v1, _mm_sad_epu8(v, zero));
            v2 = _mm_add_epi32(v2, _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), wlo));
            v2 = _mm_add_epi32(v2, _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), whi));
        }
        uint64_t t1[2], tp[2];
        uint32_t t2[4];
        _mm_storeu_si128((__m128i *)(void *)t1, v1);
        _mm_storeu_si128((__m128i *)(void *)tp, vp);
        _mm_storeu_si128((__m128i *)(void *)t2, v2);
        s2 += k * s1 + 16 * (tp[0] + tp[1]) + t2[0] + t2[1] + t2[2] + t2[3];
        s1 += t1[0] + t1[1];
        s1 %= base;
        s2 %= base;
        b += k;
        n -= k;
    }
    for (; n; n--) {
        s1 += *b++;
        s2 += s1;
    }
    return (uLong)((s2 % base) << 16 | (s1 % base));
#else
    return adler32(a, b, (uInt)n);
#endif
}

/* ---- bits, least significant first (RFC 1951 3.1.1) ---- */
typedef struct bitbuf {
    unsigned char *b;
    size_t n, cap;
    uint64_t acc; /* nacc bits not yet in b */
    int nacc;
    int oom;
} bitbuf;

static int bits_room(bitbuf *o, size_t k)
{
    if (o->oom) return 0;
    if (o->n + k <= o->cap) return 1;
    size_t cap = 2 * o->cap + k + 65536;
    unsigned char *b = realloc(o->b, cap);
    if (!b) {
        o->oom = 1;
        return 0;
    }
    o->b = b;
    o->cap = cap;
    return 1;
}

/* the n (<= 16) low bits of v */
static void bits_put(bitbuf *o, uint32_t v, int n)
{
    o->acc |= (uint64_t)v << o->nacc;
    o->nacc += n;
    if (o->nacc < 32) return;
    if (bits_room(o, 4)) {
        unsigned char *d = o->b + o->n;
        d[0] = (unsigned char)o->acc;
        d[1] = (unsigned char)(o->acc >> 8);
        d[2] = (unsigned char)(o->acc >> 16);
        d[3] = (unsigned char)(o->acc >> 24);
        o->n += 4;
    }
    o->acc >>= 32;
    o->nacc -= 32;
}

/* zero bits to a byte boundary; everything held goes to b */
static void bits_flush(bitbuf *o)
{
    o->nacc = (o->nacc + 7) & ~7;
    for (; o->nacc > 0; o->nacc -= 8, o->acc >>= 8)
        if (bits_room(o, 1)) o->b[o->n++] = (unsigned char)o->acc;
    o->acc = 0;
}

/* ---- Huffman codes ---- */
typedef struct hleaf {
    uint32_t f;
    int sym;
} hleaf;

static int hleaf_cmp(const void *a, const void *b)
{
    const hleaf *x = a, *y = b;
    if (x->f != y->f) return x->f < y->f ? -1 : 1;
    return x->sym - y->sym;
}

/* The code lengths len[0..n) (n <= 286) of a Huffman code for the
 * frequencies f, none longer than limit: the tree is built from the sorted
 * leaves with two queues (van Leeuwen's method); if it is too deep, the
 * frequencies are halved (kept non-zero) and it is built again, which
 * flattens it and ends at worst with equal frequencies.  At least two
 * symbols get a code, as zlib does (inflate takes a one-code tree only as
 * a special case).  Returns the longest length. */
int so_png_code_lengths(const uint32_t *freq, int n, int limit, unsigned char *len)
{
    uint32_t f[286], w[2 * 286];
    hleaf leaf[286];
    int parent[2 * 286], depth[2 * 286];
    int used = 0;
    for (int i = 0; i < n; i++) used += (f[i] = freq[i]) > 0;
    for (int i = 0; i < n && used < 2; i++)
        if (!f[i]) f[i] = 1, used++;
    for (;;) {
        int m = 0;
        for (int i = 0; i < n; i++)
            if (f[i]) leaf[m++] = (hleaf){f[i], i};
        qsort(leaf, (size_t)m, sizeof *leaf, hleaf_cmp);
        /* nodes 0..m-1 are the leaves, m.. the internal nodes, made in
         * order of weight: the two lightest of the two queues each time */
        for (int i = 0; i < m; i++) w[i] = leaf[i].f;
        int ql = 0, qi = m;
        for (int node = m; node < 2 * m - 1; node++) {
            int pick[2];
            for (int k = 0; k < 2; k++) pick[k] = ql < m && (qi >= node || w[ql] <= w[qi]) ? ql++ : qi++;
            w[node] = w[pick[0]] + w[pick[1]];
            parent[pick[0]] = parent[pick[1]] = node;
        }
        int deepest = 0;
        depth[2 * m - 2] = 0;
        for (int i = 2 * m - 3; i >= 0; i--) {
            depth[i] = depth[parent[i]] + 1;
            if (depth[i] > deepest) deepest = depth[i];
        }
        if (deepest <= limit) {
            memset(len, 0, (size_t)n);
            for (int i = 0; i < m; i++) len[leaf[i].sym] = (unsigned char)depth[i];
            return deepest;
        }
        for (int i = 0; i < n; i++)
            if (f[i]) f[i] = (f[i] >> 1) | 1;
    }
}

/* The canonical codes of the lengths (RFC 1951 3.2.2), bit-reversed, as
 * Huffman codes are sent most significant bit first. */
static void huff_codes(const unsigned char *len, int n, uint16_t *code)
{
    int count[16] = {0}, next[16] = {0};
    for (int i = 0; i < n; i++) count[len[i]]++;
    count[0] = 0;
    for (int b = 1, c = 0; b < 16; b++) next[b] = c = (c + count[b - 1]) << 1;
    for (int i = 0; i < n; i++) {
        unsigned v = len[i] ? (unsigned)next[len[i]]++ : 0, r = 0;
        for (int k = 0; k < len[i]; k++, v >>= 1) r = (r << 1) | (v & 1);
        code[i] = (uint16_t)r;
    }
}

/* ---- deflate symbols (RFC 1951 3.2.5) ---- */
/* match length 3..258: its code 257..285, extra bits and their value */
static int length_code(int l, int *nb, int *xv)
{
    const int x = l - 3;
    if (x < 8 || x == 255) {
        *nb = *xv = 0;
        return x < 8 ? 257 + x : 285;
    }
    const int b = 31 - __builtin_clz((unsigned)x);
    *nb = b - 2;
    *xv = x & ((1 << (b - 2)) - 1);
    return 257 + 4 * (b - 1) + ((x >> (b - 2)) & 3);
}

/* distance 1..32768: its code 0..29, extra bits and their value */
static int distance_code(int d, int *nb, int *xv)
{
    const int x = d - 1;
    if (x < 4) {
        *nb = *xv = 0;
        return x;
    }
    const int b = 31 - __builtin_clz((unsigned)x);
    *nb = b - 1;
    *xv = x & ((1 << (b - 1)) - 1);
    return 2 * b + ((x >> (b - 1)) & 1);
}

/* a symbol: a literal byte, or MATCH | length << 16 | (distance - 1) */
#define MATCH 0x80000000u

typedef struct block {
    uint32_t sym[BLOCK_TOKENS];
    int n;
    uint32_t lit_f[286], dist_f[30];
    /* by the hash of 4 bytes, where they were last seen (base + p), or ~0 */
    uint32_t last[1 << HASH_BITS];
} block;

static const unsigned char clen_order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

/* The block's symbols as one dynamic-Huffman block (RFC 1951 3.2.7),
 * BFINAL if final; the block is emptied. */
static void block_write(bitbuf *o, block *bk, int final)
{
    bk->lit_f[256] = 1; /* end of block */
    unsigned char len[286 + 30], *dlen = len + 286;
    so_png_code_lengths(bk->lit_f, 286, 15, len);
    so_png_code_lengths(bk->dist_f, 30, 15, dlen);
    int nlit = 286, ndist = 30;
    while (nlit > 257 && !len[nlit - 1]) nlit--;
    while (ndist > 1 && !dlen[ndist - 1]) ndist--;
    /* both codes' lengths as one sequence, run-length coded: 16 repeats
     * the length before 3-6 times, 17 and 18 are 3-10 and 11-138 zeros */
    unsigned char seq[286 + 30], rs[286 + 30], rx[286 + 30];
    memcpy(seq, len, (size_t)nlit);
    memcpy(seq + nlit, dlen, (size_t)ndist);
    const int ns = nlit + ndist;
    int nr = 0;
    uint32_t cf[19] = {0};
    for (int i = 0; i < ns;) {
        int run = 1;
        while (i + run < ns && seq[i + run] == seq[i]) run++;
        if (!seq[i] && run >= 3) {
            const int r = run > 138 ? 138 : run;
            rs[nr] = r >= 11 ? 18 : 17;
            rx[nr] = (unsigned char)(r - (r >= 11 ? 11 : 3));
            cf[rs[nr++]]++;
            i += r;
            continue;
        }
        rs[nr] = seq[i];
        rx[nr] = 0;
        cf[rs[nr++]]++;
        if (seq[i] && run >= 4) {
            const int r = run - 1 > 6 ? 6 : run - 1;
            rs[nr] = 16;
            rx[nr] = (unsigned char)(r - 3);
            cf[rs[nr++]]++;
            i += r;
        }
        i++;
    }
    unsigned char clen[19];
    uint16_t ccode[19];
    so_png_code_lengths(cf, 19, 7, clen);
    huff_codes(clen, 19, ccode);
    int nclen = 19;
    while (nclen > 4 && !clen[clen_order[nclen - 1]]) nclen--;
    bits_put(o, final ? 1u : 0u, 1);
    bits_put(o, 2, 2); /* dynamic Huffman codes */
    bits_put(o, (uint32_t)(nlit - 257), 5);
    bits_put(o, (uint32_t)(ndist - 1), 5);
    bits_put(o, (uint32_t)(nclen - 4), 4);
    for (int i = 0; i < nclen; i++) bits_put(o, clen[clen_order[i]], 3);
    static const unsigned char rep_bits[3] = {2, 3, 7};
    for (int i = 0; i < nr; i++) {
        bits_put(o, ccode[rs[i]], clen[rs[i]]);
        if (rs[i] >= 16) bits_put(o, rx[i], rep_bits[rs[i] - 16]);
    }
    uint16_t code[286], dcode[30];
    huff_codes(len, 286, code);
    huff_codes(dlen, 30, dcode);
    for (int i = 0; i < bk->n; i++) {
        const uint32_t s = bk->sym[i];
        if (!(s & MATCH)) {
            bits_put(o, code[s], len[s]);
            continue;
        }
        int nb, xv, c = length_code((int)(s >> 16 & 0x1ff), &nb, &xv);
        bits_put(o, code[c], len[c]);
        if (nb) bits_put(o, (uint32_t)xv, nb);
        c = distance_code((int)(s & 0xffff) + 1, &nb, &xv);
        bits_put(o, dcode[c], dlen[c]);
        if (nb) bits_put(o, (uint32_t)xv, nb);
    }
    bits_put(o, code[256], len[256]);
    bk->n = 0;
    memset(bk->lit_f, 0, sizeof bk->lit_f);
    memset(bk->dist_f, 0, sizeof bk->dist_f);
}

/* how many of the first max bytes of a and b agree */
static int match_length(const unsigned char *a, const unsigned char *b, int max)
{
    int k = 0;
    for (; k + 8 <= max; k += 8) {
        uint64_t x, y;
        memcpy(&x, a + k, 8);
        memcpy(&y, b + k, 8);
        if (x != y) return k + (__builtin_ctzll(x ^ y) >> 3);
    }
    while (k < max && a[k] == b[k]) k++;
    return k;
}

/* The symbols of s[p0, p1) into bk (a full block is written to o first).
 * s[0, p0) is what the decoder has produced just before (at most a row is
 * looked at, and the buffer: s[0] is byte base of the part).  Greedy: at
 * each byte the longer of the matches at distance 3 (the pixel before) and
 * one row (the pixel above); if neither gives 4 bytes, the last place the
 * same 4 bytes were seen (one entry per hash, no chains: text and shapes
 * repeated along a row); a match if at least 3 bytes, else a literal. */
static void match_rows(const unsigned char *s, size_t p0, size_t p1, size_t row, block *bk, bitbuf *o,
                       size_t base)
{
    uint32_t *tab = bk->last;
    const size_t up = row <= MAX_DIST ? row : 0;
    for (size_t p = p0; p < p1;) {
        if (bk->n == BLOCK_TOKENS) block_write(o, bk, 0);
        const int max = p1 - p < MAX_MATCH ? (int)(p1 - p) : MAX_MATCH;
        int l = p >= 3 ? match_length(s + p, s + p - 3, max) : 0, d = 3;
        if (l < max && up && p >= up) {
            const int lu = match_length(s + p, s + p - up, max);
            if (lu > l) l = lu, d = (int)up;
        }
        if (l < 4 && max >= 4) {
            const uint32_t v = s[p] | (uint32_t)s[p + 1] << 8 | (uint32_t)s[p + 2] << 16 | (uint32_t)s[p + 3] << 24;
            const uint32_t h = (v * 2654435761u) >> (32 - HASH_BITS);
            const size_t c = tab[h];
            tab[h] = (uint32_t)(base + p);
            if (c != 0xffffffffu && c >= base && base + p - c <= MAX_DIST) {
                const int lh = match_length(s + p, s + (c - base), max);
                if (lh > l) l = lh, d = (int)(base + p - c);
            }
        }
        int nb, xv;
        if (l >= 3) {
            bk->sym[bk->n++] = MATCH | (uint32_t)l << 16 | (uint32_t)(d - 1);
            bk->lit_f[length_code(l, &nb, &xv)]++;
            bk->dist_f[distance_code(d, &nb, &xv)]++;
            p += (size_t)l;
        } else {
            bk->sym[bk->n++] = s[p];
            bk->lit_f[s[p]]++;
            p++;
        }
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
    int oom;
} part;

/* The rows are made CHUNK_ROWS at a time in a buffer that stays in the
 * cache (a buffer of all rows would cost a page fault every 4 kB; matches
 * stop at the end of a chunk), after the row before them, which matches
 * may reach. */
static void *compress_part(void *arg)
{
    part *p = arg;
    const size_t rowlen = 3 * (size_t)p->w + 1;
    unsigned char *raw = malloc(rowlen * (CHUNK_ROWS + 1) + 1);
    block *bk = calloc(1, sizeof *bk);
    bitbuf o = {0};
    p->nraw = rowlen * (size_t)(p->r1 - p->r0);
    if (!raw || !bk || !bits_room(&o, p->nraw / 16)) {
        p->oom = 1;
        free(raw);
        free(bk);
        free(o.b);
        return NULL;
    }
    size_t have = 0; /* bytes of history before the chunk */
    memset(bk->last, 0xff, sizeof bk->last);
    size_t base = 0; /* where raw[0] is among the part's bytes */
    if (p->r0 > 0) {
        raw_row(p->page + (size_t)(p->r0 - 1) * (size_t)p->stride, p->w, raw);
        have = rowlen;
    }
    uLong adler = adler32(0L, Z_NULL, 0);
    for (int r = p->r0; r < p->r1; r += CHUNK_ROWS) {
        const int n = p->r1 - r < CHUNK_ROWS ? p->r1 - r : CHUNK_ROWS;
        for (int k = 0; k < n; k++)
            raw_row(p->page + (size_t)(r + k) * (size_t)p->stride, p->w, raw + have + rowlen * (size_t)k);
        const size_t end = have + rowlen * (size_t)n;
        match_rows(raw, have, end, rowlen, bk, &o, base);
        base += end - rowlen;
        adler = adler_update(adler, raw + have, end - have);
        memmove(raw, raw + end - rowlen, rowlen);
        have = rowlen;
    }
    block_write(&o, bk, p->last);
    if (!p->last) { /* BFINAL 0, BTYPE 00, to the byte; LEN 0, NLEN ~0 */
        bits_put(&o, 0, 3);
        bits_flush(&o);
        bits_put(&o, 0, 16);
        bits_put(&o, 0xffff, 16);
    }
    bits_flush(&o);
    p->adler = adler;
    p->oom = o.oom;
    p->out = o.b;
    p->nout = o.n;
    free(bk);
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
 * deflate, 32 kB window, FLEVEL 0: the fastest coding), the
 * parts, the big-endian Adler-32 of all rows. */
static unsigned char *zlib_stream(part *p, int np, size_t *n)
{
    size_t total = 2 + 4;
    for (int k = 0; k < np; k++) total += p[k].nout;
    unsigned char *s = malloc(total);
    if (!s) return NULL;
    s[0] = 0x78;
    s[1] = 0x01;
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
        if (p[k].oom) rc = so_error_set(err, SO_EENV, "%s: out of memory for the PNG writer", name);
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
