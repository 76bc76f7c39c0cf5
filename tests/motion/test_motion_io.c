/* Motion file I/O: the three formats, round trips through the writers, and
 * strict validation of bad files (SO_EINPUT with file:line). */
#include "../tap.h"
#include "swingopt/motion.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char tmpdir[256];

static so_motion *parse(const char *text, const char *name, so_motion_read_opts *o, int *rc,
                        so_error *err)
{
    so_motion *mo = NULL;
    so_error_clear(err);
    *rc = so_motion_parse(text, name, o, &mo, err);
    return mo;
}

/* --- the three formats ----------------------------------------------- */

static void test_simm(void)
{
    const char *text =
        "name my_swing\n"
        "datacolumns 3\n"
        "datarows 4\n"
        "range 0.000000 0.300000\n"
        "endheader\n"
        "time hip_angle pelvis_tx\n"
        "0.0 10.5 0.25\n"
        "0.1 11.5 0.26\n"
        "0.2\t12.5\t0.27\r\n"
        "0.3  13.5   0.28\n"
        "\n";
    so_error err;
    int rc;
    so_motion *mo = parse(text, "a.mot", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo, "SIMM file parses (rc %d: %s)", rc, err.msg);
    if (!mo) return;
    tap_ok(mo->format == SO_FMT_SIMM && mo->in_degrees == 1,
           "SIMM detected (format %d), degrees by SIMM convention (%d)", mo->format,
           mo->in_degrees);
    tap_ok(mo->nrow == 4 && mo->ncol == 3 && !strcmp(mo->name, "my_swing"),
           "SIMM: 4 rows x 3 columns, name '%s'", mo->name);
    tap_ok(so_motion_column(mo, "pelvis_tx") == 2 && so_motion_column(mo, "nope") == -1,
           "SIMM: column lookup by label");
    TAP_NEAR(so_motion_get(mo, 2, 1), 12.5, 0, "SIMM: tab-separated row with CRLF, value");
    TAP_NEAR(so_motion_get(mo, 3, 2), 0.28, 0, "SIMM: multiple spaces, value");
    tap_ok(mo->line && mo->line[0] == 7 && mo->line[3] == 10, "SIMM: row line numbers (%d, %d)",
           mo->line ? mo->line[0] : -1, mo->line ? mo->line[3] : -1);
    so_motion_free(mo);
}

static void test_opensim(void)
{
    const char *text =
        "Coordinates\n"
        "version=1\n"
        "nRows=4\t\t\n"
        "nColumns=4\n"
        "inDegrees=no\n"
        "\n"
        "Units are S.I. units (second, meters, Newtons, ...)\n"
        "endheader\n"
        "time\tpelvis_tilt\tpelvis_tx\tknee_angle_r\n"
        "  0.00000000\t 0.1\t 0.61\t -0.5\n"
        "  0.01666667\t 0.2\t 0.62\t -0.6\n"
        "  0.03333333\t 0.3\t 0.63\t -0.7\n"
        "  0.05000000\t 0.4\t 0.64\t -0.8\n";
    so_error err;
    int rc;
    so_motion *mo = parse(text, "ik.mot", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo, "OpenSim v1 file parses (rc %d: %s)", rc, err.msg);
    if (!mo) return;
    tap_ok(mo->format == SO_FMT_OPENSIM && mo->in_degrees == 0 && !strcmp(mo->name, "Coordinates"),
           "OpenSim detected (%d), inDegrees=no read (%d), name from free-text first line '%s'",
           mo->format, mo->in_degrees, mo->name);
    tap_ok(strstr(mo->comment, "Units are S.I.") != NULL, "OpenSim: free text kept as comment");
    TAP_NEAR(so_motion_get(mo, 3, 3), -0.8, 0, "OpenSim: value");
    so_motion_free(mo);

    /* space-separated labels, inDegrees=yes */
    const char *text2 =
        "trial\nversion=1\ninDegrees=yes\nendheader\n"
        "time pelvis_tilt hip_flexion_r\n"
        "0 1 20\n1 2 30\n2 3 40\n3 4 50\n";
    mo = parse(text2, "b.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo && mo->in_degrees == 1 && mo->ncol == 3,
           "OpenSim with space-separated labels and inDegrees=yes (rc %d: %s)", rc, err.msg);
    so_motion_free(mo);

    /* no inDegrees: decided by magnitude */
    const char *text3 =
        "trial\nversion=1\nendheader\n"
        "time\thip_flexion_r\n0\t0.1\n1\t0.2\n2\t0.3\n3\t0.4\n";
    mo = parse(text3, "c.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo && mo->in_degrees == 0,
           "OpenSim without inDegrees, angles within 2 pi: radians (%d)", mo ? mo->in_degrees : -1);
    so_motion_free(mo);
    const char *text4 =
        "trial\nversion=1\nendheader\n"
        "time\thip_flexion_r\n0\t10\n1\t20\n2\t30\n3\t40\n";
    mo = parse(text4, "d.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo && mo->in_degrees == 1,
           "OpenSim without inDegrees, angles up to 40: degrees (%d)", mo ? mo->in_degrees : -1);
    so_motion_free(mo);
    /* forced units win over the header */
    so_motion_read_opts o = {0};
    o.units = SO_UNITS_DEG;
    mo = parse(text, "ik.mot", &o, &rc, &err);
    tap_ok(rc == SO_OK && mo && mo->in_degrees == 1, "forced degrees override inDegrees=no");
    so_motion_free(mo);
}

static void test_dat(void)
{
    char text[8192] = "";
    for (int r = 0; r < 5; r++) {
        size_t len = strlen(text);
        snprintf(text + len, sizeof text - len, "%g", 0.01 * r);
        for (int c = 1; c < 19; c++) {
            len = strlen(text);
            snprintf(text + len, sizeof text - len, " %g", r + 0.5 * c);
        }
        strcat(text, "\n");
    }
    so_error err;
    int rc;
    so_motion *mo = parse(text, "gait_swing.dat", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo, ".dat parses (rc %d: %s)", rc, err.msg);
    if (!mo) return;
    tap_ok(mo->format == SO_FMT_DAT && mo->ncol == 19 && mo->nrow == 5 && mo->in_degrees,
           ".dat: headerless detected, 19 columns, 5 rows, degrees");
    tap_ok(!strcmp(mo->label[4], "hip_angle") && !strcmp(mo->label[10], "hip_angle_vel") &&
           !strcmp(mo->label[18], "ankle_angle_acc"),
           ".dat default labels: %s, %s, %s", mo->label[4], mo->label[10], mo->label[18]);
    TAP_NEAR(so_motion_get(mo, 4, 18), 4 + 9.0, 0, ".dat value");
    so_motion_free(mo);

    /* own labels */
    const char *lab[3] = {"time", "a", "b"};
    so_motion_read_opts o = {0};
    o.dat_labels = lab;
    o.dat_nlabels = 3;
    mo = parse("0 1 2\n1 2 3\n2 3 4\n3 4 5\n", "x.dat", &o, &rc, &err);
    tap_ok(rc == SO_OK && mo && !strcmp(mo->label[2], "b"), ".dat with given labels");
    so_motion_free(mo);
}

/* --- round trips ------------------------------------------------------ */

static double val(int r, int c)
{
    return c == 0 ? 0.004104 * r : (c % 2 ? 1.0 : -1.0) * (13.1 * c + sin(0.7 * r * c)) * pow(10.0, c % 4 - 2);
}

static int same_table(const so_motion *a, const so_motion *b, double rel, double *worst)
{
    if (a->nrow != b->nrow || a->ncol != b->ncol) return 0;
    *worst = 0;
    for (int c = 0; c < a->ncol; c++) {
        if (strcmp(a->label[c], b->label[c])) return 0;
        for (int r = 0; r < a->nrow; r++) {
            double x = so_motion_get(a, r, c), y = so_motion_get(b, r, c);
            double e = fabs(x - y) / (fabs(x) > 1e-300 ? fabs(x) : 1.0);
            if (e > *worst) *worst = e;
        }
    }
    return *worst <= rel;
}

static void test_round_trips(void)
{
    static const char *const labels[19] = {
        "time", "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle", "knee_angle",
        "ankle_angle", "pelvis_tx_vel", "pelvis_ty_vel", "pelvis_rotation_vel",
        "hip_angle_vel", "knee_angle_vel", "ankle_angle_vel", "pelvis_tx_acc",
        "pelvis_ty_acc", "pelvis_rotation_acc", "hip_angle_acc", "knee_angle_acc",
        "ankle_angle_acc"};
    int nrow = 37;
    so_motion *a = so_motion_create(nrow, 19, labels);
    for (int r = 0; r < nrow; r++)
        for (int c = 0; c < 19; c++) so_motion_set(a, r, c, val(r, c));
    snprintf(a->name, sizeof a->name, "trip");
    char p[512];
    so_error err = {0};
    double worst = 0;
    int same;
    /* %.10g: relative change at most 5e-10 */
    const double rel = 5.1e-10;

    snprintf(p, sizeof p, "%s/sub/dir/trip.mot", tmpdir);
    int rc = so_motion_write_simm(p, a, &err);
    so_motion *b = NULL;
    if (!rc) rc = so_motion_read(p, NULL, &b, &err);
    tap_ok(rc == SO_OK && b && b->format == SO_FMT_SIMM && !strcmp(b->name, "trip"),
           "SIMM write (creating directories) then read (rc %d: %s)", rc, err.msg);
    if (b) {
        same = same_table(a, b, rel, &worst);
        tap_ok(same, "SIMM round trip: all values within %.2g relative "
               "(worst %.3g)", rel, worst);
        tap_ok(b->in_degrees == 1, "SIMM round trip: degrees");
    }
    char tmpname[600];
    snprintf(tmpname, sizeof tmpname, "%s.tmp.%ld", p, (long)getpid());
    tap_ok(access(tmpname, F_OK) != 0, "no temporary file left behind");
    so_motion_free(b);
    b = NULL;

    snprintf(p, sizeof p, "%s/trip.dat", tmpdir);
    rc = so_motion_write_dat(p, a, &err);
    if (!rc) rc = so_motion_read(p, NULL, &b, &err);
    tap_ok(rc == SO_OK && b && b->format == SO_FMT_DAT, ".dat write then read (rc %d: %s)", rc,
           err.msg);
    if (b) {
        same = same_table(a, b, rel, &worst);
        tap_ok(same, ".dat round trip: all values within %.2g relative "
               "(worst %.3g)", rel, worst);
    }
    so_motion_free(b);
    b = NULL;

    /* OpenSim in radians -> SIMM writer (degrees) -> read: angle columns
     * scaled by 180/pi, others untouched */
    char text[65536];
    int n = snprintf(text, sizeof text, "Coordinates\nversion=1\nnRows=%d\nnColumns=4\n"
                     "inDegrees=no\nendheader\ntime\tpelvis_tilt\tpelvis_tx\tknee_angle_r_u\n", nrow);
    for (int r = 0; r < nrow; r++)
        n += snprintf(text + n, sizeof text - (size_t)n, "%.10g\t%.10g\t%.10g\t%.10g\n",
                      val(r, 0), 0.002 * val(r, 3), val(r, 5), val(r, 6));
    snprintf(p, sizeof p, "%s/os.sto", tmpdir);
    FILE *fp = fopen(p, "w");
    fputs(text, fp);
    fclose(fp);
    so_motion *os = NULL;
    rc = so_motion_read(p, NULL, &os, &err);
    tap_ok(rc == SO_OK && os && os->format == SO_FMT_OPENSIM && !os->in_degrees,
           "OpenSim file read (rc %d: %s)", rc, err.msg);
    if (os) {
        double w = 0;
        for (int r = 0; r < nrow; r++) {
            double e = fabs(so_motion_get(os, r, 1) - 0.002 * val(r, 3)) / fabs(0.002 * val(r, 3));
            if (e > w) w = e;
        }
        tap_ok(w <= rel, "OpenSim read: values to print precision (worst %.3g)", w);
        snprintf(p, sizeof p, "%s/os.mot", tmpdir);
        rc = so_motion_write_simm(p, os, &err);
        if (!rc) rc = so_motion_read(p, NULL, &b, &err);
        tap_ok(rc == SO_OK && b && b->in_degrees, "OpenSim -> SIMM file (rc %d: %s)", rc, err.msg);
        if (b) {
            double wa = 0, wt = 0, wu = 0;
            for (int r = 0; r < nrow; r++) {
                double x = so_motion_get(os, r, 1) * 180.0 / M_PI;
                wa = fmax(wa, fabs(so_motion_get(b, r, 1) - x) / fabs(x));
                wt = fmax(wt, fabs(so_motion_get(b, r, 2) - so_motion_get(os, r, 2)) /
                                  fabs(so_motion_get(os, r, 2)));
                x = so_motion_get(os, r, 3) * 180.0 / M_PI;
                wu = fmax(wu, fabs(so_motion_get(b, r, 3) - x) / fabs(x));
            }
            tap_ok(wa <= rel && wu <= rel && wt <= rel,
                   "radians -> SIMM: angle and angular speed columns x 180/pi (worst %.3g, "
                   "%.3g), translation unchanged (worst %.3g)", wa, wu, wt);
        }
        so_motion_free(b);
    }
    so_motion_free(os);

    /* a non-finite value: error, and no file under the final name */
    snprintf(p, sizeof p, "%s/nan.mot", tmpdir);
    so_motion_set(a, 3, 4, NAN);
    rc = so_motion_write_simm(p, a, &err);
    tap_ok(rc != SO_OK && access(p, F_OK) != 0, "writing a NaN fails (rc %d: %s), no file written",
           rc, err.msg);
    so_motion_free(a);
}

/* --- the writer's numbers, byte for byte against printf ---------------- */

static unsigned long long xs_state = 88172645463325252ULL;
static unsigned long long xs_next(void)
{
    xs_state ^= xs_state << 13;
    xs_state ^= xs_state >> 7;
    xs_state ^= xs_state << 17;
    return xs_state;
}

/* The writers format numbers themselves (src/motion/motion_write.c,
 * fmt_g10), not with printf: every value must come out as printf's
 * "%.10g" would write it.  Values: magnitudes uniform in log over
 * [1e-17, 1e17] (both signs; outside [1e-15, 1e15) the writer hands over
 * to printf), random bit patterns (every finite exponent), exact ties at
 * the tenth digit (q + 1/2) 10^e and (q + 1/2) 2^-s, where the last digit
 * is rounded to even, each with its two neighbours, and the edges of the
 * writer's cases (10^k, 9.9999999995 10^k, ...). */
static void test_writer_digits(void)
{
    enum { NBASE = 60000, NROW = 3 * NBASE + 64 };
    static const char *const labels[1] = {"time"};
    so_motion *mo = so_motion_create(NROW, 1, labels);
    int r = 0;
    for (int i = 0; i < NBASE; i++) {
        unsigned long long b = xs_next();
        double x;
        switch (i % 4) {
        case 0:
            x = pow(10.0, -17.0 + 34.0 * (double)(b >> 11) / 9007199254740992.0);
            if (b & 1) x = -x;
            break;
        case 1:
            memcpy(&x, &b, sizeof x);
            if (!isfinite(x)) x = 1.0;
            break;
        case 2:
            x = ((double)(xs_next() % 100000000000ULL) + 0.5) * pow(10.0, (double)((int)(b % 40) - 20));
            break;
        default:
            x = ldexp((double)(xs_next() % 20000000000ULL) + 0.5, -(int)(b % 60));
            break;
        }
        so_motion_set(mo, r++, 0, x);
        so_motion_set(mo, r++, 0, nextafter(x, 0.0));
        so_motion_set(mo, r++, 0, nextafter(x, INFINITY));
    }
    static const double edge[] = {1234567890.5, 1234567891.5, 0.5, 2.5, 9999999999.5, 9999999998.5,
                                  12345678905.0, 12345678915.0, 1e15, 9.9999999995e14, 1e-15,
                                  9.99999999995e-5, 9.9999999995e-5, 1e-4, 1e10, 1e9, 0.1, 1.0 / 3,
                                  0.0, 5e-324, 1e300, 1.5e-15, 123456789012345678.0};
    for (size_t i = 0; i < sizeof edge / sizeof *edge && r + 2 < NROW; i++) {
        so_motion_set(mo, r++, 0, edge[i]);
        so_motion_set(mo, r++, 0, -nextafter(edge[i], 1e308));
    }
    mo->nrow = r;
    char p[512];
    snprintf(p, sizeof p, "%s/digits.dat", tmpdir);
    so_error err = {0};
    int rc = so_motion_write_dat(p, mo, &err);
    tap_ok(rc == SO_OK, "%d values written (rc %d: %s)", r, rc, err.msg);
    FILE *fp = fopen(p, "r");
    int differ = 0, lines = 0;
    char line[128], want[64], first[400] = "";
    while (fp && fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\n")] = '\0';
        if (lines < r) {
            double x = so_motion_get(mo, lines, 0);
            snprintf(want, sizeof want, "%.10g", x == 0.0 ? 0.0 : x);
            if (strcmp(line, want)) {
                if (!differ++)
                    snprintf(first, sizeof first, " (first: %.17g written '%s', printf '%s')", x, line, want);
            }
        }
        lines++;
    }
    if (fp) fclose(fp);
    tap_ok(lines == r && differ == 0, "every value written as printf's %%.10g: %d lines of %d, %d differ%s",
           lines, r, differ, first);
    so_motion_free(mo);
}

/* --- validation -------------------------------------------------------- */

static void bad(const char *what, const char *text, const char *where, const char *word)
{
    so_error err;
    int rc;
    so_motion *mo = parse(text, "bad.mot", NULL, &rc, &err);
    tap_ok(rc == SO_EINPUT && !mo && err.code == SO_EINPUT && strstr(err.msg, where) &&
           strstr(err.msg, word),
           "%s: SO_EINPUT at '%s' mentioning '%s' (rc %d: %s)", what, where, word, rc, err.msg);
    so_motion_free(mo);
}

#define SIMM_HEAD "name x\ndatacolumns 3\ndatarows 4\nrange 0 3\nendheader\ntime hip_angle pelvis_tx\n"

static void test_bad_files(void)
{
    bad("empty file", "", "bad.mot:", "empty");
    bad("blank lines only", "\n  \n\t\n", "bad.mot:", "empty");
    bad("truncated row", SIMM_HEAD "0 1 2\n1 1 2\n2 1\n3 1 2\n", "bad.mot:9:", "truncated");
    bad("too many fields", SIMM_HEAD "0 1 2\n1 1 2 7\n2 1 2\n3 1 2\n", "bad.mot:8:", "4 fields");
    bad("non-numeric field", SIMM_HEAD "0 1 2\n1 abc 2\n2 1 2\n3 1 2\n", "bad.mot:8:", "not a number");
    bad("trailing junk in a number", SIMM_HEAD "0 1 2\n1 1.5x 2\n2 1 2\n3 1 2\n", "bad.mot:8:", "hip_angle");
    bad("NaN", SIMM_HEAD "0 1 2\n1 1 2\n2 nan 2\n3 1 2\n", "bad.mot:9:", "not finite");
    bad("Inf", SIMM_HEAD "0 1 2\n1 1 -inf\n2 1 2\n3 1 2\n", "bad.mot:8:", "not finite");
    bad("overflow", SIMM_HEAD "0 1 2\n1 1 1e999\n2 1 2\n3 1 2\n", "bad.mot:8:", "not finite");
    bad("repeated time", SIMM_HEAD "0 1 2\n1 1 2\n1 1 2\n3 1 2\n", "bad.mot:9:", "repeats");
    bad("decreasing time", SIMM_HEAD "0 1 2\n1 1 2\n0.5 1 2\n3 1 2\n", "bad.mot:9:", "before");
    bad("fewer than 4 rows",
        "name x\ndatacolumns 3\ndatarows 3\nrange 0 3\nendheader\ntime hip_angle pelvis_tx\n"
        "0 1 2\n1 1 2\n2 1 2\n", "bad.mot:9:", "at least 4");
    bad("no data rows", SIMM_HEAD, "bad.mot:6:", "no data rows");
    bad("duplicated label",
        "name x\ndatacolumns 3\ndatarows 4\nendheader\ntime hip_angle hip_angle\n"
        "0 1 2\n1 1 2\n2 1 2\n3 1 2\n", "bad.mot:5:", "twice");
    /* datarows / nRows disagreeing with the rows: tolerated (test_tolerated) */
    bad("datacolumns disagrees",
        "name x\ndatacolumns 4\ndatarows 4\nendheader\ntime hip_angle pelvis_tx\n"
        "0 1 2\n1 1 2\n2 1 2\n3 1 2\n", "bad.mot:2:", "datacolumns");
    bad("datarows not a number", "name x\ndatarows many\nendheader\ntime a\n0 1\n", "bad.mot:2:", "integer");
    bad("range not two numbers", "name x\nrange 0\nendheader\ntime a\n0 1\n", "bad.mot:2:", "range");
    bad("nColumns disagrees",
        "x\nnColumns=3\nendheader\ntime\ta\n0\t1\n1\t1\n2\t1\n3\t1\n", "bad.mot:2:", "nColumns");
    bad("inDegrees neither yes nor no", "x\ninDegrees=maybe\nendheader\ntime\ta\n0\t1\n",
        "bad.mot:2:", "yes or no");
    bad("degrees in a radians file",
        "x\ninDegrees=no\nendheader\ntime\tknee_angle_r\tpelvis_tx\n0\t-0.5\t20\n1\t-0.6\t21\n"
        "2\t-57.3\t22\n3\t-0.7\t23\n", "bad.mot:7:", "looks like degrees");
    bad("first column not time", "name x\nendheader\nframe a\n0 1\n1 1\n2 1\n3 1\n",
        "bad.mot:3:", "time");
    bad("numbers where the labels belong", "name x\nendheader\n0 1\n1 1\n2 1\n3 1\n",
        "bad.mot:3:", "labels");
    bad("nothing after endheader", "name x\nendheader\n\n", "bad.mot:2:", "labels");
    bad("text without endheader", "hello world\n0 1\n", "bad.mot:1:", "endheader");
    bad(".dat with 8 columns", "0 1 2 3 4 5 6 7\n1 1 2 3 4 5 6 7\n", "bad.mot:1:", "8 columns");
    bad(".dat row with a missing field",
        "0 1 2 3 4 5 6\n1 1 2 3 4 5 6\n2 1 2 3 4 5\n3 1 2 3 4 5 6\n", "bad.mot:3:", "truncated");

    so_motion *mo = NULL;
    so_error err = {0};
    int rc = so_motion_read("/nonexistent/dir/x.mot", NULL, &mo, &err);
    tap_ok(rc == SO_EINPUT && !mo && strstr(err.msg, "/nonexistent/dir/x.mot"),
           "missing file: SO_EINPUT naming the file (%s)", err.msg);

    so_motion_read_opts o = {0};
    o.format = SO_FMT_DAT;
    mo = parse(SIMM_HEAD "0 1 2\n1 1 2\n2 1 2\n3 1 2\n", "bad.dat", &o, &rc, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "bad.dat:5:"),
           "header in a file forced to .dat: error at the endheader line (%s)", err.msg);
    so_motion_free(mo);
}

static void test_angle_labels(void)
{
    static const struct { const char *l; int angle; } cases[] = {
        {"hip_angle", 1}, {"knee_angle_vel", 1}, {"pelvis_rotation_acc", 1},
        {"pelvis_tilt", 1}, {"hip_flexion_r", 1}, {"knee_angle_r_u", 1},
        {"lumbar_extension", 1}, {"pelvis_list", 1},
        {"time", 0}, {"pelvis_tx", 0}, {"pelvis_ty_vel", 0}, {"hip_angle_torque", 0},
        {"pelvis_rotation_torque", 0}, {"ground_force_vy", 0}, {"1_ground_torque_x", 0},
        {"", 0}};
    int bad_n = 0;
    char which[512] = "";
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (so_label_is_angle(cases[i].l) != cases[i].angle) {
            bad_n++;
            strncat(which, cases[i].l, sizeof which - strlen(which) - 2);
            strcat(which, " ");
        }
    tap_ok(bad_n == 0, "so_label_is_angle on %zu labels (wrong: %s)",
           sizeof cases / sizeof cases[0], which);
}

/* Issue 14 item 2: what real files hold and the reader tolerates. */
static void test_tolerated(void)
{
    so_error err;
    int rc;
    /* a GRF-style SIMM header whose datarows is larger than the rows */
    const char *grf =
        "name grf\ndatacolumns 2\ndatarows 901\nrange 0 0.4\nendheader\n"
        "time\tground_force_vy\n0\t700\n0.1\t650\n0.2\t10\n0.3\t0\n0.4\t400\n";
    so_motion *mo = parse(grf, "grf.mot", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo->nrow == 5 && so_motion_get(mo, 4, 1) == 400.0 &&
           strstr(mo->warning, "grf.mot:3: datarows says 901 but the file has 5 data rows"),
           "datarows 901 over 5 rows: the 5 rows read, warning names file:line, 901 and 5 "
           "(rc %d: %s / %s)", rc, err.msg, mo ? mo->warning : "");
    so_motion_free(mo);
    /* an OpenSim .sto whose nRows is smaller */
    const char *sto =
        "states\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\n"
        "time\tknee_angle_r\n0\t1\n0.01\t2\n0.02\t3\n0.03\t4\n";
    mo = parse(sto, "rra.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo->nrow == 4 && strstr(mo->warning, "rra.sto:3: nRows=2 but the file "
                                                              "has 4 data rows"),
           "nRows=2 over 4 rows: read, warned (%s)", mo ? mo->warning : err.msg);
    so_motion_free(mo);
    /* RRA's repeated final time: the last row dropped; the header counted it */
    const char *rra =
        "states\nversion=1\nnRows=5\nnColumns=2\ninDegrees=yes\nendheader\n"
        "time\tknee_angle_r\n0\t1\n0.01\t2\n0.02\t3\n0.03\t4\n0.03\t4.5\n";
    mo = parse(rra, "rra.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo->nrow == 4 && so_motion_get(mo, 3, 1) == 4.0 &&
           strstr(mo->warning, "rra.sto:12: time 0.03 repeats the previous row's (line 11), the "
                  "last row: dropped") && strstr(mo->warning, "up to 0.5") &&
           !strstr(mo->warning, "nRows"),
           "repeated final time: last row dropped, 4 rows kept, no nRows warning (nRows counts "
           "the file's 5) (%s)", mo ? mo->warning : err.msg);
    so_motion_free(mo);
    /* a repeat inside the record is ambiguous: refused */
    const char *mid =
        "states\nversion=1\nnRows=5\nnColumns=2\ninDegrees=yes\nendheader\n"
        "time\tknee_angle_r\n0\t1\n0.01\t2\n0.01\t3\n0.03\t4\n0.04\t4.5\n";
    mo = parse(mid, "mid.sto", NULL, &rc, &err);
    tap_ok(rc == SO_EINPUT && !mo && strstr(err.msg, "mid.sto:10: time 0.01 repeats"),
           "a repeated time inside the record stays an error (%s)", err.msg);
    so_motion_free(mo);
    /* a clean file has no warning */
    const char *clean =
        "states\nversion=1\nnRows=4\nnColumns=2\ninDegrees=yes\nendheader\n"
        "time\tknee_angle_r\n0\t1\n0.01\t2\n0.02\t3\n0.03\t4\n";
    mo = parse(clean, "ok.sto", NULL, &rc, &err);
    tap_ok(rc == SO_OK && mo->warning[0] == '\0', "a consistent file: no warning");
    so_motion_free(mo);
}

int main(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/so_motion_io_%ld", (long)getpid());
    mkdir(tmpdir, 0777);
    test_simm();
    test_opensim();
    test_dat();
    test_round_trips();
    test_writer_digits();
    test_bad_files();
    test_angle_labels();
    test_tolerated();
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
    return tap_done();
}
