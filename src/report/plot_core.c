/* PLplot plumbing: one stream per file, serialised, atomic, quiet. */
#include "plot_priv.h"
#include "png_write.h"
#include "swingopt/plot.h"

#include <cairo.h>
#include <plplot.h>

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

/* PLplot's state (current stream, driver tables, colour maps) is global. */
static pthread_mutex_t plot_mutex = PTHREAD_MUTEX_INITIALIZER;

/* Okabe and Ito's colour-blind-safe palette (M. Okabe, K. Ito, "Color
 * Universal Design", 2008), black first; yellow left out (too pale on
 * white). */
static const int palette[SO_PLOT_NCOLOURS][3] = {
    {0, 0, 0},       /* black */
    {0, 114, 178},   /* blue */
    {213, 94, 0},    /* vermillion */
    {0, 158, 115},   /* bluish green */
    {204, 121, 167}, /* reddish purple */
    {230, 159, 0},   /* orange */
    {86, 180, 233},  /* sky blue */
};

static int device_available(const char *dev)
{
    /* plgDevs fills caller arrays of *p_ndev entries. */
    const char *menu[128], *names[128];
    const char **pm = menu, **pn = names;
    int n = 128;
    plgDevs(&pm, &pn, &n);
    for (int i = 0; i < n; i++)
        if (names[i] && !strcmp(names[i], dev)) return 1;
    return 0;
}

static const char *extension(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    if (!dot || (slash && dot < slash)) return "";
    return dot + 1;
}

const char *so_plot_device_unlocked(const char *path)
{
    const char *ext = extension(path);
    if (!strcasecmp(ext, "png"))
        return device_available("pngcairo") ? "pngcairo" : NULL;
    if (!strcasecmp(ext, "svg")) {
        /* PLplot's own SVG device: text stays text, and it needs neither
         * cairo nor pango (issue 17: a figure in ~5 ms, not ~45). */
        if (device_available("svg")) return "svg";
        return device_available("svgcairo") ? "svgcairo" : NULL;
    }
    if (!strcasecmp(ext, "pdf"))
        return device_available("pdfcairo") ? "pdfcairo" : NULL;
    return NULL;
}

/* PLplot's cairo devices (pngcairo, svgcairo, pdfcairo, extcairo) load
 * cairo, pango and fontconfig; its own devices (svg) none of them. */
static int is_cairo(const char *dev)
{
    return strstr(dev, "cairo") != NULL;
}

const char *so_plot_device_for(const char *path)
{
    pthread_mutex_lock(&plot_mutex);
    const char *dev = so_plot_device_unlocked(path);
    pthread_mutex_unlock(&plot_mutex);
    return dev;
}

static void capture_stderr(so_plot_ctx *c)
{
    c->cap = NULL;
    c->saved_fd = -1;
    const char *v = getenv("SWINGOPT_PLOT_VERBOSE");
    if (v && *v && strcmp(v, "0")) return;
    fflush(stderr);
    FILE *cap = tmpfile();
    if (!cap) return;
    int saved = dup(2);
    if (saved < 0) { fclose(cap); return; }
    if (dup2(fileno(cap), 2) < 0) { close(saved); fclose(cap); return; }
    c->cap = cap;
    c->saved_fd = saved;
}

/* Chatter from PLplot, cairo, pango or fontconfig. */
static int is_noise(const char *line)
{
    static const char *const marks[] = {
        "PLPLOT", "PLplot", "plplot", "Fontconfig", "fontconfig", "cairo", "Cairo",
        "Pango", "pango", "GLib", "(process:", "Requested device", "Can't open",
        "Program aborted",
    };
    const char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (!*p || *p == '\n') return 1;
    for (size_t i = 0; i < sizeof marks / sizeof marks[0]; i++)
        if (strstr(line, marks[i])) return 1;
    return 0;
}

/* Restore fd 2.  Captured non-noise lines go back to stderr; all captured
 * text (trimmed) is returned in keep for error messages. */
static void release_stderr(so_plot_ctx *c, char *keep, size_t keepsz)
{
    if (keep && keepsz) keep[0] = '\0';
    if (!c->cap) return;
    fflush(stderr);
    dup2(c->saved_fd, 2);
    close(c->saved_fd);
    c->saved_fd = -1;
    rewind(c->cap);
    char line[1024];
    size_t used = 0;
    while (fgets(line, sizeof line, c->cap)) {
        if (!is_noise(line)) fputs(line, stderr);
        if (keep && keepsz) {
            size_t n = strlen(line);
            while (n && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = '\0';
            if (n && used + n + 3 < keepsz) {
                if (used) { memcpy(keep + used, "; ", 2); used += 2; }
                memcpy(keep + used, line, n);
                used += n;
                keep[used] = '\0';
            }
        }
    }
    fclose(c->cap);
    c->cap = NULL;
}

/* The PNG page: a cairo image surface on memory we map ourselves.  The
 * pages of a fresh 1000 x 1200 buffer cost ~1200 page faults, ~10 ms on a
 * virtual machine, so the mapping asks for transparent huge pages (a hint:
 * without them it is an ordinary mapping).  cairo's own PNG path would
 * also keep a second copy of the page. */
static int page_open(so_plot_ctx *c, int width, int height)
{
    int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, width);
    if (stride <= 0) return -1;
    size_t bytes = (size_t)stride * (size_t)height;
    const size_t huge = (size_t)2 << 20;
    bytes = (bytes + huge - 1) / huge * huge;
    void *mem = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) return -1;
#ifdef MADV_HUGEPAGE
    madvise(mem, bytes, MADV_HUGEPAGE);
#endif
    memset(mem, 0xff, (size_t)stride * (size_t)height); /* white, in case the device paints none */
    cairo_surface_t *s = cairo_image_surface_create_for_data(mem, CAIRO_FORMAT_RGB24, width,
                                                              height, stride);
    cairo_t *cr = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS ? cairo_create(s) : NULL;
    if (!cr || cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        if (cr) cairo_destroy(cr);
        cairo_surface_destroy(s);
        munmap(mem, bytes);
        return -1;
    }
    c->page = mem;
    c->page_bytes = bytes;
    c->page_w = width;
    c->page_h = height;
    c->page_stride = stride;
    c->surface = s;
    c->cairo = cr;
    return 0;
}

static void page_close(so_plot_ctx *c)
{
    if (c->cairo) cairo_destroy(c->cairo);
    if (c->surface) cairo_surface_destroy(c->surface);
    if (c->page) munmap(c->page, c->page_bytes);
    c->cairo = c->surface = NULL;
    c->page = NULL;
}

/* A new PLplot stream on device dev (PNG: extcairo on c's page) with our
 * colours, initialised, advanced to its page, character size set; stderr
 * captured.  stream_close ends it. */
static void stream_open(so_plot_ctx *c, const char *dev, int png, int width, int height,
                        double font_scale)
{
    capture_stderr(c);
    PLINT old = 0, strm = 0;
    plgstrm(&old);
    plmkstrm(&strm);
    c->old_stream = old;
    c->stream = strm;
    if (png) {
        plsdev("extcairo");
        plspage(0, 0, width, height, 0, 0);
    } else {
        plsdev(dev);
        plsfnam(c->tmp);
        /* Vector devices take the size in points; 0.75 pt per pixel keeps
         * the nominal size equal to the PNG's at 96 dpi. */
        if (!strcmp(dev, "pngcairo"))
            plspage(0, 0, width, height, 0, 0);
        else
            plspage(0, 0, (PLINT)lround(0.75 * width), (PLINT)lround(0.75 * height), 0, 0);
    }
    plspause(0);
    plscolbg(255, 255, 255);
    plscmap0n(16);
    plscol0(SO_PLOT_COL_FG, 0, 0, 0);
    plscol0(SO_PLOT_COL_GRID, 200, 200, 200);
    for (int k = 0; k < SO_PLOT_NCOLOURS; k++)
        plscol0(SO_PLOT_COL_SERIES + k, palette[k][0], palette[k][1], palette[k][2]);
    plinit();
    if (png) pl_cmd(PLESC_DEVINIT, c->cairo);
    c->begun = 1;
    pladv(0);
    PLFLT def = 0, ht = 0;
    plgchr(&def, &ht);
    plschr(def, font_scale);
    plgchr(&def, &ht);
    PLFLT x0, x1, y0, y1;
    plgspa(&x0, &x1, &y0, &y1);
    c->ch_x = x1 > x0 ? ht / (x1 - x0) : 0.02;
    c->ch_y = y1 > y0 ? ht / (y1 - y0) : 0.02;
    plcol0(SO_PLOT_COL_FG);
}

static void stream_close(so_plot_ctx *c)
{
    if (c->begun) {
        plend1();
        plsstrm(c->old_stream);
        c->begun = 0;
    }
}

int so_plot_begin(so_plot_ctx *c, const char *path, int width, int height,
                  double font_scale, so_error *err)
{
    memset(c, 0, sizeof *c);
    c->saved_fd = -1;
    if (!path || !*path) return so_error_set(err, SO_EINPUT, "plot: no output file given");
    if (strlen(path) >= sizeof c->path)
        return so_error_set(err, SO_EINPUT, "%s: path too long", path);
    if (width < 100 || height < 100 || width > 20000 || height > 20000)
        return so_error_set(err, SO_EINPUT, "%s: plot size %dx%d out of range (100..20000)",
                            path, width, height);
    if (!(font_scale > 0.05 && font_scale < 20))
        return so_error_set(err, SO_EINPUT, "%s: font scale %g out of range", path, font_scale);

    pthread_mutex_lock(&plot_mutex);
    const char *dev = so_plot_device_unlocked(path);
    if (dev && is_cairo(dev)) so_plot_fonts(); /* before cairo and pango are loaded */
    if (!dev) {
        pthread_mutex_unlock(&plot_mutex);
        return so_error_set(err, SO_EINPUT,
                            "%s: cannot tell the plot format from the extension '%s' "
                            "(use .png, .svg or .pdf)", path, extension(path));
    }
    int rc = so_make_parent_dirs(path, err);
    if (rc) { pthread_mutex_unlock(&plot_mutex); return rc; }
    snprintf(c->path, sizeof c->path, "%s", path);
    /* PLplot exits the process when it cannot open its file: create it
     * first (a new file of an unpredictable name, never a planted link) */
    int fd = so_temp_beside(path, c->tmp, sizeof c->tmp, err);
    if (fd < 0) {
        c->tmp[0] = '\0';
        pthread_mutex_unlock(&plot_mutex);
        return err && err->code ? err->code : SO_EINPUT;
    }
    close(fd);

    /* PNG: PLplot draws with cairo into our own page (extcairo) and
     * so_png_write_xrgb32 writes the file with settings for plots.
     * SWINGOPT_PLOT_PNG_DEVICE=pngcairo selects PLplot's own PNG device
     * instead (the fallback; tests compare the two pixel for pixel). */
    const char *force = getenv("SWINGOPT_PLOT_PNG_DEVICE");
    int png = !strcmp(dev, "pngcairo") && !(force && !strcmp(force, "pngcairo")) &&
              device_available("extcairo");
    if (png) {
        rc = page_open(c, width, height);
        if (rc) {
            remove(c->tmp);
            c->tmp[0] = '\0';
            pthread_mutex_unlock(&plot_mutex);
            return so_error_set(err, SO_ENUMERIC, "%s: cannot set up a %dx%d page for the plot",
                                path, width, height);
        }
    }

    c->dev = png ? "extcairo" : dev;
    stream_open(c, dev, png, width, height, font_scale);
    so_profile_mark("plot: page and stream");
    return SO_OK;
}

/* The bytes of file src into the existing device or FIFO dst. */
static int copy_into(const char *src, const char *dst, so_error *err)
{
    FILE *in = fopen(src, "rb"), *out = in ? fopen(dst, "wb") : NULL;
    int e = in && out ? 0 : errno;
    char buf[65536];
    size_t n;
    while (!e && (n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n) e = errno ? errno : EIO;
    if (out && fclose(out) != 0 && !e) e = errno;
    if (in) fclose(in);
    return e ? so_error_set(err, so_errno_status(e), "%s: cannot write: %s", dst, strerror(e)) : SO_OK;
}

/* The file's data on disk before it is renamed into place, as every other
 * output (so_file_commit); whoever wrote it (our PNG writer or PLplot).
 * About 1 ms for a 100 kB figure on this project's machine. */
static int sync_file(const char *tmp, const char *path, so_error *err)
{
    int fd = open(tmp, O_RDONLY | O_CLOEXEC), e = fd < 0 ? errno : 0;
    /* a file system without fsync (EINVAL) or read-only (EROFS): nothing to do */
    if (fd >= 0 && fsync(fd) != 0 && errno != EINVAL && errno != EROFS) e = errno;
    if (fd >= 0) close(fd);
    return e ? so_error_set(err, so_errno_status(e), "%s: write failed: %s", path, strerror(e)) : SO_OK;
}

/* Whether the file a PLplot device wrote (tmp) ends as its format ends:
 * PLplot does not check its writes, so a full disk or a file size limit
 * leaves a file cut short that would otherwise be renamed into place.
 * SVG: "</svg>"; PDF: "%%EOF" in its last kilobyte; PNG: the IEND chunk. */
static int file_complete(const char *tmp, const char *dev)
{
    FILE *f = fopen(tmp, "rb");
    if (!f) return 0;
    char tail[1024];
    long n = 0;
    if (fseek(f, 0, SEEK_END) == 0) {
        long size = ftell(f);
        long from = size > (long)sizeof tail ? size - (long)sizeof tail : 0;
        if (size > 0 && fseek(f, from, SEEK_SET) == 0) n = (long)fread(tail, 1, (size_t)(size - from), f);
    }
    fclose(f);
    while (n > 0 && (tail[n - 1] == '\n' || tail[n - 1] == '\r' || tail[n - 1] == ' ')) n--;
    if (strstr(dev, "svg")) return n >= 6 && !memcmp(tail + n - 6, "</svg>", 6);
    if (strstr(dev, "pdf")) {
        for (long i = n - 5; i >= 0; i--)
            if (!memcmp(tail + i, "%%EOF", 5)) return 1;
        return 0;
    }
    if (strstr(dev, "png")) {
        static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
        return n >= 8 && !memcmp(tail + n - 8, iend, 8);
    }
    return 1;
}

int so_plot_end(so_plot_ctx *c, int ok, so_error *err)
{
    /* a write PLplot's device made and did not check (the file's end,
     * written by plend1, is checked by file_complete below) */
    int werr = 0;
    if (c->begun && !c->page) {
        FILE *f = NULL;
        plgfile(&f);
        errno = 0;
        if (f && (fflush(f) != 0 || ferror(f))) werr = errno ? errno : EIO;
    }
    stream_close(c);
    char captured[512];
    release_stderr(c, captured, sizeof captured);
    int rc = SO_OK;
    so_profile_mark("plot: drawn");
    if (ok && c->page) {
        cairo_surface_flush(c->surface);
        rc = so_png_write_xrgb32(c->tmp, c->path, c->page, c->page_w, c->page_h, c->page_stride, err);
        so_profile_mark("plot: PNG encoded");
    }
    page_close(c);
    if (ok && !rc) {
        struct stat st;
        if (stat(c->tmp, &st) != 0 || st.st_size == 0) {
            rc = so_error_set(err, SO_EINPUT, "%s: PLplot wrote no output%s%s", c->path,
                              captured[0] ? ": " : "", captured);
        } else if (werr || (!c->page && !file_complete(c->tmp, c->dev))) {
            rc = so_error_set(err, werr ? so_errno_status(werr) : SO_EENV,
                              "%s: cannot write: %s (PLplot's %s device stopped after %lld bytes)",
                              c->path, werr ? strerror(werr) : "the file was cut short",
                              c->dev, (long long)st.st_size);
        } else if ((rc = sync_file(c->tmp, c->path, err))) {
            /* not renamed: removed below */
        } else if (so_path_is_special(c->path)) {
            rc = copy_into(c->tmp, c->path, err); /* a device or FIFO: in place */
        } else if (rename(c->tmp, c->path) != 0) {
            int e = errno;
            rc = so_error_set(err, so_errno_status(e), "%s: cannot rename into place: %s", c->path,
                              strerror(e));
        }
    }
    if (c->tmp[0] && (!ok || rc || so_path_is_special(c->path))) remove(c->tmp);
    c->tmp[0] = '\0';
    pthread_mutex_unlock(&plot_mutex);
    return rc;
}

void so_plot_text(char *dst, size_t n, const char *src)
{
    if (!n) return;
    size_t j = 0;
    for (const char *p = src ? src : ""; *p && j + 2 < n; p++) {
        if (*p == '#') dst[j++] = '#';
        dst[j++] = *p;
    }
    dst[j] = '\0';
}

int so_plot_line_style(int k)
{
    /* PLplot's predefined styles (pllsty), so legends (which take pllsty
     * numbers) match the lines: 1 solid, 3 long dashes, 2 short dashes,
     * 5 long-short, 4 long dash short gap, 6..8 mixed. */
    static const int lsty[8] = {1, 3, 2, 5, 4, 6, 7, 8};
    return lsty[(k < 0 ? 0 : k) % 8];
}

int so_plot_colour(int k)
{
    return SO_PLOT_COL_SERIES + (k < 0 ? 0 : k) % SO_PLOT_NCOLOURS;
}

void so_plot_pen(int k, double width)
{
    plcol0(so_plot_colour(k));
    pllsty(so_plot_line_style(k));
    plwidth(width > 0 ? width : 2.0);
}

void so_plot_polyline(const double *x, const double *y, int n)
{
    int i = 0;
    while (i < n) {
        while (i < n && !(isfinite(x[i]) && isfinite(y[i]))) i++;
        int j = i;
        while (j < n && isfinite(x[j]) && isfinite(y[j])) j++;
        if (j - i >= 2) plline(j - i, x + i, y + i);
        i = j;
    }
}

/* Pay PLplot's one-time costs for the device of path (NULL: a PNG) now.
 * The cairo devices (PNG, PDF): the driver list, loading the cairo driver
 * (and pango, fontconfig and their libraries, ~47 shared objects), the
 * font configuration (so_plot_fonts) and laying out text once: ~20 ms on
 * this project's machine for the first PNG of a process, against ~12 ms
 * for the next ones.  PLplot's own SVG device needs none of that: only the
 * driver list and its driver, loaded on a stream into /dev/null.  Nothing
 * is written. */
void so_plot_preload(const char *path)
{
    pthread_mutex_lock(&plot_mutex);
    const char *dev = path ? so_plot_device_unlocked(path) : "pngcairo";
    so_plot_ctx c;
    memset(&c, 0, sizeof c);
    const int cairo = dev && is_cairo(dev);
    if (dev && !cairo) {
        /* PLplot's own devices: the driver, on a stream into /dev/null
         * (which must open: PLplot ends the process when its file does not) */
        int null_fd = open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (null_fd >= 0) {
            close(null_fd);
            snprintf(c.tmp, sizeof c.tmp, "/dev/null");
            stream_open(&c, dev, 0, 100, 100, 1.0);
            stream_close(&c);
            release_stderr(&c, NULL, 0);
        }
    }
    if (!cairo) {
        pthread_mutex_unlock(&plot_mutex);
        return;
    }
    so_plot_fonts(); /* before cairo and pango are loaded */
    if (!device_available("extcairo")) {
        pthread_mutex_unlock(&plot_mutex);
        return;
    }
    if (page_open(&c, 64, 64)) {
        pthread_mutex_unlock(&plot_mutex);
        return;
    }
    stream_open(&c, "extcairo", 1, 64, 64, 1.0);
    plvpor(0.1, 0.9, 0.1, 0.9);
    plwind(0.0, 1.0, 0.0, 1.0);
    plmtex("t", 1.0, 0.5, 0.5, "0.5 deg");
    stream_close(&c);
    release_stderr(&c, NULL, 0);
    page_close(&c);
    pthread_mutex_unlock(&plot_mutex);
}

void so_plot_title(const char *title, double x, double y, double fs)
{
    char buf[1024];
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0, 1, 0, 1);
    plschr(0.0, 1.25 * fs);
    so_plot_text(buf, sizeof buf, title);
    plcol0(SO_PLOT_COL_FG);
    plptex(x, y, 1.0, 0.0, 0.5, buf);
    plschr(0.0, fs);
}
