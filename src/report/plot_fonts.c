/* The font configuration the plots start with.
 *
 * The first text a PLplot cairo stream draws makes pango initialise
 * fontconfig (FcInit), which parses the system's configuration: on Debian
 * 12, /etc/fonts/fonts.conf and the 33 files of /etc/fonts/conf.d, with
 * expat: about 24 M instructions, every run, on the plot preload thread
 * beside the passive search.  What those files decide for the plots is
 * small: the plots ask for "sans" (PLplot's cairo driver's default
 * family), which the configuration turns into sans-serif and then into
 * DejaVu Sans, rendered antialiased with slight hinting (conf.d/10-*,
 * 11-*), unhinted below 7.5 pixels (20-unhint-small-dejavu-*).
 *
 * So when the system is that configuration, untouched, a configuration
 * that says just that (the same font and cache directories, the same
 * rules for the DejaVu families, bitmap fonts rejected as 70-no-bitmaps
 * does) is parsed from memory instead (FcConfigParseAndLoadFromMemory,
 * fontconfig 2.12.91 and later) and made current (FcConfigSetCurrent)
 * before pango first asks; FcInit then finds it and loads nothing (fontconfig
 * 2.14 fccfg.c, FcConfigInit).  The fonts themselves come from the same
 * caches.  ~1 M instructions instead of ~24 M.
 *
 * It is used only when all of these hold, else fontconfig does what it
 * always does:
 *   - none of FONTCONFIG_FILE, FONTCONFIG_PATH, FONTCONFIG_SYSROOT is set;
 *   - no user configuration (XDG_CONFIG_HOME or ~/.config fontconfig/,
 *     ~/.fonts.conf, ~/.fonts.conf.d) and no /etc/fonts/local.conf;
 *   - /etc/fonts/fonts.conf exists and conf.d holds exactly the files
 *     listed below, each a link to the file of its name in conf.avail
 *     (Debian 12's defaults: another system, or one an administrator
 *     changed, keeps its own configuration);
 *   - in the configuration made, sans-serif is DejaVu Sans, from a file
 *     that can be read.
 * SWINGOPT_PLOT_FONTS=system also keeps the system's configuration.
 * tests/report/test_plot_fonts.c checks that both configurations give the
 * same fonts and rendering settings, and the same PNG. */
#include "plot_priv.h"

#include <dirent.h>
#include <fontconfig/fontconfig.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the conf.d of Debian 12's fontconfig-config 2.14.1 with fonts-dejavu-core */
static const char *const debian_conf_d[] = {
    "10-hinting-slight.conf", "10-scale-bitmap-fonts.conf", "10-yes-antialias.conf",
    "11-lcdfilter-default.conf", "20-unhint-small-dejavu-lgc-sans-mono.conf",
    "20-unhint-small-dejavu-lgc-sans.conf", "20-unhint-small-dejavu-lgc-serif.conf",
    "20-unhint-small-dejavu-sans-mono.conf", "20-unhint-small-dejavu-sans.conf",
    "20-unhint-small-dejavu-serif.conf", "20-unhint-small-vera.conf", "30-metric-aliases.conf",
    "40-nonlatin.conf", "45-generic.conf", "45-latin.conf", "48-spacing.conf", "49-sansserif.conf",
    "50-user.conf", "51-local.conf", "57-dejavu-sans-mono.conf", "57-dejavu-sans.conf",
    "57-dejavu-serif.conf", "58-dejavu-lgc-sans-mono.conf", "58-dejavu-lgc-sans.conf",
    "58-dejavu-lgc-serif.conf", "60-generic.conf", "60-latin.conf", "65-fonts-persian.conf",
    "65-nonlatin.conf", "69-unifont.conf", "70-no-bitmaps.conf", "80-delicious.conf",
    "90-synthetic.conf",
};
#define N_CONF_D (sizeof debian_conf_d / sizeof debian_conf_d[0])

/* %s: the first font directory */
static const char config_fmt[] =
    "<fontconfig>"
    "<dir>%s</dir><dir>/usr/local/share/fonts</dir><dir prefix=\"xdg\">fonts</dir><dir>~/.fonts</dir>"
    "<cachedir>/var/cache/fontconfig</cachedir><cachedir prefix=\"xdg\">fontconfig</cachedir>"
    "<cachedir>~/.fontconfig</cachedir>"
    /* the deprecated generic names */
    "<match target=\"pattern\"><test qual=\"any\" name=\"family\"><string>sans</string></test>"
    "<edit name=\"family\" mode=\"assign\" binding=\"same\"><string>sans-serif</string></edit></match>"
    "<match target=\"pattern\"><test qual=\"any\" name=\"family\"><string>mono</string></test>"
    "<edit name=\"family\" mode=\"assign\" binding=\"same\"><string>monospace</string></edit></match>"
    /* rendering: as conf.d/10-hinting-slight, 10-yes-antialias, 11-lcdfilter-default */
    "<match target=\"pattern\">"
    "<edit name=\"hintstyle\" mode=\"append\"><const>hintslight</const></edit>"
    "<edit name=\"antialias\" mode=\"append\"><bool>true</bool></edit>"
    "<edit name=\"lcdfilter\" mode=\"append\"><const>lcddefault</const></edit></match>"
    /* no generic family: sans-serif (49-sansserif) */
    "<match target=\"pattern\">"
    "<test qual=\"all\" name=\"family\" compare=\"not_eq\"><string>sans-serif</string></test>"
    "<test qual=\"all\" name=\"family\" compare=\"not_eq\"><string>serif</string></test>"
    "<test qual=\"all\" name=\"family\" compare=\"not_eq\"><string>monospace</string></test>"
    "<edit name=\"family\" mode=\"append_last\"><string>sans-serif</string></edit></match>"
    /* the generic families (57-dejavu-*, 60-latin) */
    "<alias><family>sans-serif</family><prefer><family>DejaVu Sans</family></prefer></alias>"
    "<alias><family>serif</family><prefer><family>DejaVu Serif</family></prefer></alias>"
    "<alias><family>monospace</family><prefer><family>DejaVu Sans Mono</family></prefer></alias>"
    /* DejaVu unhinted below 7.5 pixels (20-unhint-small-dejavu-*) */
    "<match target=\"font\"><test name=\"family\"><string>DejaVu Sans</string></test>"
    "<test compare=\"less\" name=\"pixelsize\"><double>7.5</double></test>"
    "<edit name=\"hinting\"><bool>false</bool></edit></match>"
    "<match target=\"font\"><test name=\"family\"><string>DejaVu Serif</string></test>"
    "<test compare=\"less\" name=\"pixelsize\"><double>7.5</double></test>"
    "<edit name=\"hinting\"><bool>false</bool></edit></match>"
    "<match target=\"font\"><test name=\"family\"><string>DejaVu Sans Mono</string></test>"
    "<test compare=\"less\" name=\"pixelsize\"><double>7.5</double></test>"
    "<edit name=\"hinting\"><bool>false</bool></edit></match>"
    /* no bitmap fonts (70-no-bitmaps) */
    "<selectfont><rejectfont><pattern><patelt name=\"scalable\"><bool>false</bool></patelt>"
    "</pattern></rejectfont></selectfont>"
    "</fontconfig>";

static int exists(const char *dir, const char *name)
{
    char p[4200];
    snprintf(p, sizeof p, "%s%s", dir, name);
    return access(p, F_OK) == 0;
}

/* conf.d holds exactly the files of the list, each a link to conf.avail/NAME */
static int conf_d_is_debian(const char *etc, char *why, size_t n)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/conf.d", etc);
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(why, n, "no %s", dir);
        return 0;
    }
    unsigned char seen[N_CONF_D] = {0};
    size_t found = 0;
    int ok = 1;
    struct dirent *e;
    while (ok && (e = readdir(d))) {
        const size_t len = strlen(e->d_name);
        if (e->d_name[0] == '.' || len < 5 || strcmp(e->d_name + len - 5, ".conf")) continue;
        size_t k = 0;
        while (k < N_CONF_D && strcmp(debian_conf_d[k], e->d_name)) k++;
        char link[4608], target[4608];
        snprintf(link, sizeof link, "%s/%s", dir, e->d_name);
        const ssize_t t = k < N_CONF_D ? readlink(link, target, sizeof target - 1) : -1;
        if (t > 0) target[t] = '\0';
        const char *base = t > 0 ? strrchr(target, '/') : NULL;
        if (k == N_CONF_D || seen[k] || !base || strcmp(base + 1, e->d_name) || !strstr(target, "conf.avail/")) {
            snprintf(why, n, "%s is not one of Debian's default links", link);
            ok = 0;
        } else {
            seen[k] = 1;
            found++;
        }
    }
    closedir(d);
    if (ok && found != N_CONF_D) {
        snprintf(why, n, "%s holds %zu of the %zu default files", dir, found, N_CONF_D);
        ok = 0;
    }
    return ok;
}

/* the user's own configuration, which the system's includes (50-user.conf) */
static int user_config(char *why, size_t n)
{
    const char *home = getenv("HOME"), *xdg = getenv("XDG_CONFIG_HOME");
    char cfg[4096] = "";
    if (xdg && *xdg) snprintf(cfg, sizeof cfg, "%s/fontconfig", xdg);
    else if (home && *home) snprintf(cfg, sizeof cfg, "%s/.config/fontconfig", home);
    const char *hit = NULL;
    if (cfg[0] && exists(cfg, "/fonts.conf")) hit = "fonts.conf";
    else if (cfg[0] && exists(cfg, "/conf.d")) hit = "conf.d";
    else if (home && *home && exists(home, "/.fonts.conf")) hit = "~/.fonts.conf";
    else if (home && *home && exists(home, "/.fonts.conf.d")) hit = "~/.fonts.conf.d";
    if (hit) snprintf(why, n, "a user font configuration (%s%s%s)", hit[0] == '~' ? "" : cfg,
                      hit[0] == '~' ? "" : "/", hit);
    return hit != NULL;
}

int so_plot_fonts_setup(const char *etc, const char *fonts, char *why, size_t n)
{
    char scratch[8];
    if (!why || !n) why = scratch, n = sizeof scratch;
    why[0] = '\0';
    static const char *const env[] = {"FONTCONFIG_FILE", "FONTCONFIG_PATH", "FONTCONFIG_SYSROOT"};
    for (size_t k = 0; k < 3; k++)
        if (getenv(env[k])) {
            snprintf(why, n, "%s is set", env[k]);
            return 0;
        }
    const char *mode = getenv("SWINGOPT_PLOT_FONTS");
    if (mode && !strcmp(mode, "system")) {
        snprintf(why, n, "SWINGOPT_PLOT_FONTS=system");
        return 0;
    }
    if (user_config(why, n)) return 0;
    if (!exists(etc, "/fonts.conf") || exists(etc, "/local.conf")) {
        snprintf(why, n, "%s/%s", etc, exists(etc, "/fonts.conf") ? "local.conf exists" : "fonts.conf is missing");
        return 0;
    }
    if (!conf_d_is_debian(etc, why, n)) return 0;
    /* fontconfig is loaded on first use (src/util/lazy_load.c), here
     * before cairo and pango are: opened again after them, in a process
     * with threads, glibc would drop the list of its dependencies it has
     * (72 bytes valgrind calls lost).  FcConfigParseAndLoadFromMemory
     * came with 2.12.91. */
    if (FcGetVersion() < 21291) {
        snprintf(why, n, "fontconfig 2.13 or later not found");
        return 0;
    }
    char *xml = malloc(sizeof config_fmt + strlen(fonts));
    FcConfig *c = xml ? FcConfigCreate() : NULL;
    if (xml) sprintf(xml, config_fmt, fonts);
    int ok = c && FcConfigParseAndLoadFromMemory(c, (const FcChar8 *)xml, FcTrue) && FcConfigBuildFonts(c);
    free(xml);
    /* sans-serif must be DejaVu Sans, readable */
    FcPattern *p = ok ? FcNameParse((const FcChar8 *)"sans-serif") : NULL;
    FcPattern *m = NULL;
    if (p) {
        FcConfigSubstitute(c, p, FcMatchPattern);
        FcDefaultSubstitute(p);
        FcResult r;
        m = FcFontMatch(c, p, &r);
    }
    FcChar8 *family = NULL, *file = NULL;
    const int made = ok;
    ok = m && FcPatternGetString(m, FC_FAMILY, 0, &family) == FcResultMatch &&
         FcPatternGetString(m, FC_FILE, 0, &file) == FcResultMatch && !strcmp((const char *)family, "DejaVu Sans") &&
         access((const char *)file, R_OK) == 0;
    if (!made) snprintf(why, n, "fontconfig refused the configuration made in memory");
    else if (!ok) snprintf(why, n, "no DejaVu Sans under %s", fonts);
    if (m) FcPatternDestroy(m);
    if (p) FcPatternDestroy(p);
    if (ok) ok = FcConfigSetCurrent(c); /* it keeps its own reference */
    if (c) FcConfigDestroy(c);
    return ok;
}

static pthread_once_t fonts_once = PTHREAD_ONCE_INIT;

static void fonts_default(void)
{
    so_plot_fonts_setup("/etc/fonts", "/usr/share/fonts", NULL, 0);
}

void so_plot_fonts(void)
{
    pthread_once(&fonts_once, fonts_default);
}
