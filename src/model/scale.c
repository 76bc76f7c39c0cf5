/* A leg model scaled to another subject.
 *
 * Femur and tibia: Winter (1990), Biomechanics and Motor Control of Human
 * Movement, 2nd ed., Table 3.1 -- mass fractions 0.100 M and 0.0465 M, COM
 * 0.433 L from the proximal end, radius of gyration about the COM 0.323 L
 * (thigh) and 0.302 L (leg); segment lengths from height after Drillis and
 * Contini as reported by Winter: thigh 0.245 H, leg 0.246 H.
 * Pelvis and foot: the lab's values (McConville et al. 1980 scaled to 75 kg,
 * 1.77 m) scaled geometrically -- masses with M, lengths with H, moments of
 * inertia with M H^2.
 * Ix, Iy of femur and tibia as in problems/leg_model.sd: Ix = Iz, Iy of a
 * solid cylinder whose radius scales with sqrt(M / H) (volume ~ M, length
 * ~ H). */
#include "swingopt/model.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct sbuf {
    char *s;
    size_t n, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (!b->s) return;
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
        if (k < 0) return;
        if ((size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        char *ns = realloc(b->s, b->cap * 2 + (size_t)k);
        if (!ns) { free(b->s); b->s = NULL; return; }
        b->s = ns;
        b->cap = b->cap * 2 + (size_t)k;
    }
}

char *so_model_scaled_text(double M, double H, so_error *err)
{
    if (!(M >= 20.0 && M <= 250.0)) {
        so_error_set(err, SO_EINPUT, "--mass %g kg is outside the range 20-250 kg", M);
        return NULL;
    }
    if (!(H >= 1.0 && H <= 2.5)) {
        so_error_set(err, SO_EINPUT, "--height %g m is outside the range 1.0-2.5 m", H);
        return NULL;
    }
    const double M0 = 75.0, H0 = 1.77;
    double km = M / M0, kh = H / H0, ki = km * kh * kh, kr = sqrt(km / kh);
    double Lt = 0.245 * H, Ls = 0.246 * H;
    double mf = 0.100 * M, mt = 0.0465 * M;
    double ft = 0.433 * Lt, fb = 0.567 * Lt, tt = 0.433 * Ls, tb = 0.567 * Ls;
    double Izf = mf * pow(0.323 * Lt, 2), Izt = mt * pow(0.302 * Ls, 2);
    double rf = 0.075 * kr, rt = 0.050 * kr;
    double Iyf = mf * rf * rf / 2, Iyt = mt * rt * rt / 2;

    sbuf b = {malloc(8192), 0, 8192};
    sb_printf(&b, "# leg model scaled by swingopt %s to M = %g kg, H = %g m\n", SO_VERSION, M, H);
    sb_printf(&b, "# (see problems/leg_model.sd for the frames, signs and assumptions)\n#\n");
    sb_printf(&b, "# Winter (1990) Table 3.1, lengths after Drillis and Contini:\n");
    sb_printf(&b, "#   thigh L = 0.245 H = %.5f m, leg L = 0.246 H = %.5f m\n", Lt, Ls);
    sb_printf(&b, "#   femur mass 0.100 M = %.4f kg, tibia mass 0.0465 M = %.4f kg\n", mf, mt);
    sb_printf(&b, "#   femur COM 0.433 L = %.5f m below the hip, 0.567 L = %.5f m above the knee\n", ft, fb);
    sb_printf(&b, "#   tibia COM 0.433 L = %.5f m below the knee, 0.567 L = %.5f m above the ankle\n", tt, tb);
    sb_printf(&b, "#   femur Iz = m (0.323 L)^2 = %.5f, tibia Iz = m (0.302 L)^2 = %.5f kg m^2\n", Izf, Izt);
    sb_printf(&b, "#   Ix = Iz; Iy = m r^2/2, r = %.4f m (thigh), %.4f m (leg), r ~ sqrt(M/H)\n", rf, rt);
    sb_printf(&b, "# Pelvis and foot: the lab's values scaled by M/75 (mass), H/1.77 (lengths)\n");
    sb_printf(&b, "#   and (M/75)(H/1.77)^2 (inertia).\n\n");
    sb_printf(&b, "gravity = 0 -9.81 0\n\n");
    sb_printf(&b, "body = pelvis inb = ground joint = planar\nmass = %.5f\n", 11.77 * km);
    sb_printf(&b, "inertia = %.6f 0 0\n          0 %.6f 0\n          0 0 %.6f\n", 0.1030 * ki, 0.0871 * ki, 0.0579 * ki);
    sb_printf(&b, "bodytojoint = %.5f 0 0\ninbtojoint = 0 0 0\n", 0.0707 * kh);
    sb_printf(&b, "pin = 1 0 0\npin = 0 1 0\npin = 0 0 1\nprescribed = ? ? ?\n");
    sb_printf(&b, "#@ names = pelvis_tx pelvis_ty pelvis_rotation\n\n");
    sb_printf(&b, "body = femur inb = pelvis joint = pin\nmass = %.5f\n", mf);
    sb_printf(&b, "inertia = %.6f 0 0\n          0 %.6f 0\n          0 0 %.6f\n", Izf, Iyf, Izf);
    sb_printf(&b, "bodytojoint = 0 %.5f 0\ninbtojoint = 0 %.5f 0\n", ft, -0.0661 * kh);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = hip_angle\n\n");
    sb_printf(&b, "body = tibia inb = femur joint = pin\nmass = %.5f\n", mt);
    sb_printf(&b, "inertia = %.6f 0 0\n          0 %.6f 0\n          0 0 %.6f\n", Izt, Iyt, Izt);
    sb_printf(&b, "bodytojoint = 0 %.5f 0\ninbtojoint = 0 %.5f 0\n", tt, -fb);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = knee_angle\n\n");
    sb_printf(&b, "body = calcn inb = tibia joint = pin\nmass = %.5f\n", 1.45 * km);
    sb_printf(&b, "inertia = %.6f 0 0\n          0 %.6f 0\n          0 0 %.6f\n", 0.0015 * ki, 0.0040 * ki, 0.0040 * ki);
    sb_printf(&b, "bodytojoint = %.5f %.5f 0\ninbtojoint = 0 %.5f 0\n", -0.034 * kh, 0.020 * kh, -tb);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = ankle_angle\n");
    if (!b.s) so_error_set(err, SO_EENV, "out of memory");
    return b.s;
}
