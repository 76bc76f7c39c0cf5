/* A leg model scaled to another subject.
 *
 * One source of truth: the lab's leg, problems/leg_model.sd (compiled into
 * the library, so_model_default), holds every number of the 75 kg, 1.77 m
 * subject.  Two ways to scale it (so_segments):
 *
 * SO_SEGMENTS_LAB (the default): the lab's leg scaled geometrically --
 * masses with M/75, lengths with H/1.77, moments of inertia with
 * (M/75)(H/1.77)^2 (a body of the same shape and density profile, all
 * dimensions times H/1.77, mass times M/75).  At 75 kg, 1.77 m it is the
 * built-in model, number for number.
 *
 * SO_SEGMENTS_WINTER: femur and tibia from Winter (1990), Biomechanics and
 * Motor Control of Human Movement, 2nd ed., Table 3.1 -- mass fractions
 * 0.100 M and 0.0465 M, COM 0.433 L from the proximal end, radius of
 * gyration about the COM 0.323 L (thigh) and 0.302 L (leg); segment lengths
 * from height after Drillis and Contini as reported by Winter: thigh
 * 0.245 H, leg 0.246 H.  Ix = Iz, Iy of a solid cylinder whose radius
 * scales with sqrt(M / H) (volume ~ M, length ~ H), as argued in
 * problems/leg_model.sd.  Pelvis and foot as for SO_SEGMENTS_LAB.  At 75 kg
 * this gives femur 7.50 kg and tibia 3.49 kg against the lab's 7.76 and
 * 3.71 kg, and the ankle 0.2469 m below the tibia COM against 0.243 m. */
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

/* The numbers of one body that the .sd text carries (diagonal inertia;
 * joint points in the xy plane, as in the lab's leg). */
typedef struct seg {
    double mass, I[3], btj[2], itj[2];
} seg;

int so_segments_parse(const char *name, so_segments *out)
{
    if (!strcmp(name, "lab")) *out = SO_SEGMENTS_LAB;
    else if (!strcmp(name, "winter")) *out = SO_SEGMENTS_WINTER;
    else return -1;
    return 0;
}

/* the lab's body b scaled geometrically */
static seg lab_seg(const so_body *b, double km, double kh)
{
    seg s;
    s.mass = b->mass * km;
    for (int k = 0; k < 3; k++) s.I[k] = b->inertia[4 * k] * km * kh * kh;
    for (int k = 0; k < 2; k++) {
        s.btj[k] = b->btj[k] * kh;
        s.itj[k] = b->itj[k] * kh;
    }
    return s;
}

static void print_body(sbuf *b, const char *name, const char *inb, const char *joint,
                       const seg *s)
{
    /* %.10g: the lab's numbers come back as written in leg_model.sd at
     * 75 kg, 1.77 m (7.76 * 1 prints 7.76) */
    sb_printf(b, "body = %s inb = %s joint = %s\nmass = %.10g\n", name, inb, joint, s->mass);
    sb_printf(b, "inertia = %.10g 0 0\n          0 %.10g 0\n          0 0 %.10g\n", s->I[0], s->I[1],
              s->I[2]);
    sb_printf(b, "bodytojoint = %.10g %.10g 0\ninbtojoint = %.10g %.10g 0\n", s->btj[0] + 0.0,
              s->btj[1] + 0.0, s->itj[0] + 0.0, s->itj[1] + 0.0);
}

char *so_model_scaled_text_segments(double M, double H, so_segments segments, so_error *err)
{
    if (!(M >= 20.0 && M <= 250.0)) {
        so_error_set(err, SO_EINPUT, "--mass %g kg is outside the range 20-250 kg", M);
        return NULL;
    }
    if (!(H >= 1.0 && H <= 2.5)) {
        so_error_set(err, SO_EINPUT, "--height %g m is outside the range 1.0-2.5 m", H);
        return NULL;
    }
    if (segments != SO_SEGMENTS_LAB && segments != SO_SEGMENTS_WINTER) {
        so_error_set(err, SO_EINPUT, "unknown segment table %d (lab or winter)", (int)segments);
        return NULL;
    }
    so_model *lab = so_model_default(err);
    if (!lab) return NULL;
    const double M0 = 75.0, H0 = 1.77;
    double km = M / M0, kh = H / H0;
    seg s[4];
    for (int i = 0; i < 4; i++) s[i] = lab_seg(&lab->body[i], km, kh);
    so_model_free(lab);

    sbuf b = {malloc(8192), 0, 8192};
    sb_printf(&b, "# leg model scaled by swingopt %s to M = %g kg, H = %g m (--segments %s)\n",
              SO_VERSION, M, H, segments == SO_SEGMENTS_LAB ? "lab" : "winter");
    sb_printf(&b, "# (see problems/leg_model.sd for the frames, signs and assumptions)\n#\n");
    if (segments == SO_SEGMENTS_WINTER) {
        double Lt = 0.245 * H, Ls = 0.246 * H;
        double mf = 0.100 * M, mt = 0.0465 * M;
        double ft = 0.433 * Lt, fb = 0.567 * Lt, tt = 0.433 * Ls, tb = 0.567 * Ls;
        double Izf = mf * pow(0.323 * Lt, 2), Izt = mt * pow(0.302 * Ls, 2);
        double kr = sqrt(km / kh), rf = 0.075 * kr, rt = 0.050 * kr;
        double Iyf = mf * rf * rf / 2, Iyt = mt * rt * rt / 2;
        s[1] = (seg){mf, {Izf, Iyf, Izf}, {0, ft}, {0, s[1].itj[1]}};
        s[2] = (seg){mt, {Izt, Iyt, Izt}, {0, tt}, {0, -fb}};
        s[3].itj[1] = -tb;
        sb_printf(&b, "# Winter (1990) Table 3.1, lengths after Drillis and Contini:\n");
        sb_printf(&b, "#   thigh L = 0.245 H = %.5f m, leg L = 0.246 H = %.5f m\n", Lt, Ls);
        sb_printf(&b, "#   femur mass 0.100 M = %.4f kg, tibia mass 0.0465 M = %.4f kg\n", mf, mt);
        sb_printf(&b, "#   femur COM 0.433 L = %.5f m below the hip, 0.567 L = %.5f m above the knee\n", ft, fb);
        sb_printf(&b, "#   tibia COM 0.433 L = %.5f m below the knee, 0.567 L = %.5f m above the ankle\n", tt, tb);
        sb_printf(&b, "#   femur Iz = m (0.323 L)^2 = %.5f, tibia Iz = m (0.302 L)^2 = %.5f kg m^2\n", Izf, Izt);
        sb_printf(&b, "#   Ix = Iz; Iy = m r^2/2, r = %.4f m (thigh), %.4f m (leg), r ~ sqrt(M/H)\n", rf, rt);
        sb_printf(&b, "# Pelvis, foot and hip centre: the lab's values (problems/leg_model.sd)\n"
                      "#   scaled by M/75 (mass), H/1.77 (lengths) and (M/75)(H/1.77)^2 (inertia).\n\n");
    } else {
        sb_printf(&b, "# The lab's leg (problems/leg_model.sd, 75 kg, 1.77 m) scaled geometrically:\n"
                      "#   masses x M/75 = %.6g, lengths x H/1.77 = %.6g,\n"
                      "#   inertia x (M/75)(H/1.77)^2 = %.6g.\n\n",
                  km, kh, km * kh * kh);
    }
    sb_printf(&b, "gravity = 0 -9.81 0\n\n");
    print_body(&b, "pelvis", "ground", "planar", &s[0]);
    sb_printf(&b, "pin = 1 0 0\npin = 0 1 0\npin = 0 0 1\nprescribed = ? ? ?\n");
    sb_printf(&b, "#@ names = pelvis_tx pelvis_ty pelvis_rotation\n\n");
    print_body(&b, "femur", "pelvis", "pin", &s[1]);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = hip_angle\n\n");
    print_body(&b, "tibia", "femur", "pin", &s[2]);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = knee_angle\n\n");
    print_body(&b, "calcn", "tibia", "pin", &s[3]);
    sb_printf(&b, "pin = 0 0 1\nprescribed = ?\n#@ names = ankle_angle\n");
    if (!b.s) so_error_set(err, SO_EENV, "out of memory");
    return b.s;
}

char *so_model_scaled_text(double M, double H, so_error *err)
{
    return so_model_scaled_text_segments(M, H, SO_SEGMENTS_LAB, err);
}
