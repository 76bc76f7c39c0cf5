/* The font configuration made in memory for plots (src/report/plot_fonts.c):
 * every reason to keep the system's configuration is honoured (the
 * user's environment variables and files, a changed conf.d, a local.conf,
 * fonts that are not there), and where the configuration is made it gives
 * the same font and the same rendering settings as the system's for every
 * request a plot can make, and a passive plot byte for byte the same as
 * with FONTCONFIG_FILE naming the system's configuration. */
#include "../tap.h"
#include "report_util.h"

#include "report/plot_priv.h"

#include <dirent.h>
#include <fontconfig/fontconfig.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[256];

/* An /etc/fonts under dir/NAME: fonts.conf and a conf.d linking every
 * file the system's conf.d links, but drop (if not NULL) and with extra
 * (if not NULL) as a regular file. */
static void fake_etc(char *etc, size_t n, const char *name, const char *drop, const char *extra)
{
    snprintf(etc, n, "%s/%s", dir, name);
    char p[1024], q[1024];
    mkdir(etc, 0700);
    snprintf(p, sizeof p, "%s/fonts.conf", etc);
    FILE *f = fopen(p, "w");
    if (f) fclose(f);
    snprintf(p, sizeof p, "%s/conf.d", etc);
    mkdir(p, 0700);
    DIR *d = opendir("/etc/fonts/conf.d");
    struct dirent *e;
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.' || (drop && !strcmp(drop, e->d_name))) continue;
        snprintf(p, sizeof p, "%s/conf.d/%s", etc, e->d_name);
        snprintf(q, sizeof q, "/usr/share/fontconfig/conf.avail/%s", e->d_name);
        if (symlink(q, p) != 0) printf("# symlink %s: failed\n", p);
    }
    if (d) closedir(d);
    if (extra) {
        snprintf(p, sizeof p, "%s/conf.d/%s", etc, extra);
        f = fopen(p, "w");
        if (f) fclose(f);
    }
}

static void remove_tree(void)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("# could not remove %s\n", dir);
}

/* The configuration made with no font directories: the system's font
 * directory given as dir/nofonts, and the XDG data directories (where
 * <dir prefix="xdg"> also looks, fontconfig 2.14) elsewhere too. */
static int no_fonts(char *why, size_t n)
{
    static const char *const var[] = {"XDG_DATA_HOME", "XDG_DATA_DIRS"};
    char *old[2], p[600];
    snprintf(p, sizeof p, "%s/nofonts", dir);
    for (int k = 0; k < 2; k++) {
        const char *v = getenv(var[k]);
        old[k] = v ? strdup(v) : NULL;
        setenv(var[k], p, 1);
    }
    int r = so_plot_fonts_setup("/etc/fonts", p, why, n);
    for (int k = 0; k < 2; k++) {
        if (old[k]) setenv(var[k], old[k], 1);
        else unsetenv(var[k]);
        free(old[k]);
    }
    return r;
}

static void refused(const char *what, const char *etc, const char *fonts, const char *want)
{
    char why[512];
    int r = so_plot_fonts_setup(etc, fonts, why, sizeof why);
    tap_ok(r == 0 && strstr(why, want), "%s: the system's configuration kept ('%s')", what, why);
}

/* font and rendering settings for a request under config c, as text */
static char *resolved(FcConfig *c, const char *spec)
{
    FcPattern *p = FcNameParse((const FcChar8 *)spec);
    FcConfigSubstitute(c, p, FcMatchPattern);
    FcDefaultSubstitute(p);
    FcResult r;
    FcPattern *m = FcFontMatch(c, p, &r);
    char *s = m ? (char *)FcNameUnparse(m) : NULL;
    if (m) FcPatternDestroy(m);
    FcPatternDestroy(p);
    return s;
}

int main(void)
{
    if (!scratch_dir(dir, sizeof dir, "fonts")) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    char why[512], etc[512];
    /* whether this machine's /etc/fonts is one the configuration is made
     * for: all but the fonts checked, without fonts */
    no_fonts(why, sizeof why);
    const int debian = strstr(why, "no DejaVu Sans") && file_exists("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");

    /* the user's settings */
    setenv("FONTCONFIG_FILE", "/etc/fonts/fonts.conf", 1);
    refused("FONTCONFIG_FILE set", "/etc/fonts", "/usr/share/fonts", "FONTCONFIG_FILE");
    unsetenv("FONTCONFIG_FILE");
    setenv("FONTCONFIG_PATH", "/etc/fonts", 1);
    refused("FONTCONFIG_PATH set", "/etc/fonts", "/usr/share/fonts", "FONTCONFIG_PATH");
    unsetenv("FONTCONFIG_PATH");
    setenv("SWINGOPT_PLOT_FONTS", "system", 1);
    refused("SWINGOPT_PLOT_FONTS=system", "/etc/fonts", "/usr/share/fonts", "SWINGOPT_PLOT_FONTS");
    unsetenv("SWINGOPT_PLOT_FONTS");
    const char *home = getenv("HOME"), *xdg = getenv("XDG_CONFIG_HOME");
    char *home0 = home ? strdup(home) : NULL, *xdg0 = xdg ? strdup(xdg) : NULL;
    char p[1024];
    unsetenv("XDG_CONFIG_HOME");
    setenv("HOME", dir, 1);
    snprintf(p, sizeof p, "%s/.fonts.conf", dir);
    FILE *f = fopen(p, "w");
    if (f) fclose(f);
    refused("a ~/.fonts.conf", "/etc/fonts", "/usr/share/fonts", ".fonts.conf");
    remove(p);
    snprintf(p, sizeof p, "%s/xdg", dir);
    mkdir(p, 0700);
    setenv("XDG_CONFIG_HOME", p, 1);
    snprintf(p, sizeof p, "%s/xdg/fontconfig", dir);
    mkdir(p, 0700);
    snprintf(p, sizeof p, "%s/xdg/fontconfig/fonts.conf", dir);
    f = fopen(p, "w");
    if (f) fclose(f);
    refused("$XDG_CONFIG_HOME/fontconfig/fonts.conf", "/etc/fonts", "/usr/share/fonts", "xdg/fontconfig/fonts.conf");
    remove(p);
    if (home0) setenv("HOME", home0, 1);
    else unsetenv("HOME");
    if (xdg0) setenv("XDG_CONFIG_HOME", xdg0, 1);
    else unsetenv("XDG_CONFIG_HOME");
    free(home0);
    free(xdg0);

    /* the administrator's */
    fake_etc(etc, sizeof etc, "dropped", "10-hinting-slight.conf", NULL);
    refused("conf.d without 10-hinting-slight.conf", etc, "/usr/share/fonts", "32 of the 33");
    fake_etc(etc, sizeof etc, "extra", NULL, "10-sub-pixel-rgb.conf");
    refused("conf.d with another file", etc, "/usr/share/fonts", "10-sub-pixel-rgb.conf");
    fake_etc(etc, sizeof etc, "plain", "10-yes-antialias.conf", "10-yes-antialias.conf");
    refused("a conf.d file that is not a link", etc, "/usr/share/fonts", "10-yes-antialias.conf");
    fake_etc(etc, sizeof etc, "local", NULL, NULL);
    snprintf(p, sizeof p, "%s/local.conf", etc);
    f = fopen(p, "w");
    if (f) fclose(f);
    refused("a local.conf", etc, "/usr/share/fonts", "local.conf");
    refused("no fonts.conf", dir, "/usr/share/fonts", "fonts.conf is missing");

    if (!debian) {
        tap_skip("/etc/fonts is not Debian 12's default or DejaVu Sans is missing: "
                 "the configuration made in memory is not used here");
        remove_tree();
        return tap_done();
    }
    /* the fonts */
    int r = no_fonts(why, sizeof why);
    tap_ok(r == 0 && strstr(why, "no DejaVu Sans"), "no DejaVu Sans in the font directories: the system's "
           "configuration kept ('%s')", why);

    /* made: the same fonts and settings as the system's configuration */
    int made = so_plot_fonts_setup("/etc/fonts", "/usr/share/fonts", why, sizeof why);
    tap_ok(made == 1, "Debian's default /etc/fonts: the configuration is made (%d '%s')", made, why);
    FcConfig *mine = FcConfigGetCurrent(), *sys = FcInitLoadConfigAndFonts();
    static const char *const family[] = {"sans", "sans-serif", "sans serif", "DejaVu Sans", "serif",
                                         "monospace", "mono"};
    static const char *const style[] = {"", ":weight=bold", ":slant=italic", ":weight=bold:slant=italic"};
    static const double px[] = {4, 7, 7.4, 7.6, 9.5, 10.4167, 13.3333, 20, 48};
    int n = 0, same = 0;
    char first[256] = "";
    for (size_t a = 0; a < sizeof family / sizeof *family; a++)
        for (size_t b = 0; b < sizeof style / sizeof *style; b++)
            for (size_t c = 0; c < sizeof px / sizeof *px; c++) {
                char spec[256];
                snprintf(spec, sizeof spec, "%s:pixelsize=%g%s", family[a], px[c], style[b]);
                char *x = resolved(mine, spec), *y = resolved(sys, spec);
                n++;
                if (x && y && !strcmp(x, y)) same++;
                else if (!first[0]) snprintf(first, sizeof first, "%s", spec);
                free(x);
                free(y);
            }
    tap_ok(n == 252 && same == n,
           "%d of %d requests (7 families, 4 styles, 9 sizes across the 7.5-pixel unhinting rule) give the "
           "same font, file and rendering settings as the system's configuration%s%s",
           same, n, first[0] ? "; first different: " : "", first);
    FcConfigDestroy(sys);

    /* a passive plot made with each is byte for byte the same */
    const char *exe = getenv("SWINGOPT_EXE");
    if (!exe || !file_exists(exe)) {
        tap_skip("SWINGOPT_EXE not set: the plots are not compared");
    } else {
        char cmd[4096], a[600], b[600];
        snprintf(a, sizeof a, "%s/made.png", dir);
        snprintf(b, sizeof b, "%s/system.png", dir);
        snprintf(cmd, sizeof cmd,
                 "cd '%s' && '%s' passive --quiet --out m.mot --summary m.json --plot '%s' && "
                 "FONTCONFIG_FILE=/etc/fonts/fonts.conf '%s' passive --quiet --out s.mot --summary s.json "
                 "--plot '%s'",
                 dir, exe, a, exe, b);
        int st = system(cmd);
        long na = 0, nb = 0;
        char *sa = slurp(a, &na), *sb = slurp(b, &nb);
        tap_ok(st == 0 && sa && sb && na > 10000 && na == nb && !memcmp(sa, sb, (size_t)na),
               "passive plot with the configuration made and with FONTCONFIG_FILE=/etc/fonts/fonts.conf: "
               "%ld and %ld bytes, identical: %s", na, nb, sa && sb && na == nb && !memcmp(sa, sb, (size_t)na) ? "yes" : "no");
        free(sa);
        free(sb);
    }
    remove_tree();
    return tap_done();
}
