/* so_compare against closed forms: sin(w t) against sin(w t + phi) over
 * whole periods has RMS difference sqrt2 |sin(phi/2)|, largest difference
 * 2 |sin(phi/2)|, correlation cos(phi), RMS 1/sqrt2 each; names matched
 * across naming schemes and units; bad input refused. */
#include "../tap.h"
#include "swingopt/compare.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static so_motion *table(int n, double t0, double dt, const char *l1, const char *l2,
                        double phi, double scale, int in_degrees)
{
    const char *labels[3] = {"time", l1, l2};
    so_motion *mo = so_motion_create(n, 3, labels);
    mo->in_degrees = in_degrees;
    for (int k = 0; k < n; k++) {
        double t = t0 + k * dt;
        so_motion_set(mo, k, 0, t);
        so_motion_set(mo, k, 1, sin(2 * M_PI * t + phi));
        so_motion_set(mo, k, 2, scale * 40.0 * cos(2 * M_PI * t + phi));
    }
    return mo;
}

int main(void)
{
    so_error err = {0};
    double phi = 0.4;
    int N = 200;
    /* A: one period at N samples; B: finer and longer, another naming */
    so_motion *A = table(N, 0.0, 1.0 / N, "hip_angle_torque", "knee_angle", 0.0, 1.0, 1);
    so_motion *B = table(1300, -0.1, 1.0 / 1000, "hip_flexion_r_moment",
                         "/jointset/knee_r/knee_angle_r/value", phi, M_PI / 180.0, 0);
    snprintf(A->path, sizeof A->path, "A.mot");
    snprintf(B->path, sizeof B->path, "B.sto");
    so_compare_result r;
    int rc = so_compare(A, B, NULL, &r, &err);
    tap_ok(rc == SO_OK && r.ncol == 2 && r.n == N, "compare: %d columns matched, %d rows (%s)",
           r.ncol, r.n, rc ? err.msg : "ok");
    if (rc) return tap_done();
    so_compare_column *h = &r.col[0], *k = &r.col[1];
    tap_ok(!strcmp(h->name_b, "hip_flexion_r_moment") && h->kind == SO_LABEL_FORCE &&
           !strcmp(h->unit, "N m"), "hip_angle_torque matched to %s (%s)", h->name_b, h->unit);
    double s2 = sin(phi / 2);
    TAP_NEAR(h->rms_diff, sqrt(2.0) * s2, 1e-9, "RMS of sin - shifted sin = sqrt2 sin(phi/2)");
    TAP_NEAR(h->corr, cos(phi), 1e-9, "correlation = cos(phi)");
    TAP_NEAR(h->rms_a, sqrt(0.5), 1e-12, "RMS of A = 1/sqrt2");
    TAP_NEAR(h->rms_b, sqrt(0.5), 1e-9, "RMS of B (interpolated) = 1/sqrt2");
    tap_ok(h->max_diff <= 2 * s2 + 1e-9 && h->max_diff >= 2 * s2 * cos(M_PI / N) - 1e-9,
           "largest difference %.9f within the sampled bound [%.9f, %.9f]", h->max_diff,
           2 * s2 * cos(M_PI / N), 2 * s2);
    /* knee: A in degrees, B in radians: compared in degrees */
    tap_ok(!strcmp(k->unit, "deg") && k->angle, "Moco label matched to knee_angle, in %s",
           k->unit);
    TAP_NEAR(k->rms_diff, sqrt(2.0) * 40.0 * s2, 1e-7,
             "knee (40 cos, degrees vs radians) RMS difference = 40 sqrt2 sin(phi/2) deg");
    so_compare_result_free(&r);

    /* window: half a period */
    so_compare_opts o = {.has_from = 1, .from = 0.25, .has_to = 1, .to = 0.75,
                         .columns = "hip_flexion_r_moment"};
    rc = so_compare(A, B, &o, &r, &err);
    tap_ok(rc == SO_OK && r.ncol == 1 && r.n == N / 2 + 1 && fabs(r.t0 - 0.25) < 1e-12 &&
           fabs(r.t1 - 0.75) < 1e-12, "window 0.25-0.75 s, one column by B's name: %d rows "
           "%.3f-%.3f", r.n, r.t0, r.t1);
    so_compare_result_free(&r);

    o = (so_compare_opts){.has_from = 1, .from = 2.0, .has_to = 1, .to = 3.0};
    rc = so_compare(A, B, &o, &r, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "holds 0 rows"), "window outside the data: %s",
           err.msg);
    o = (so_compare_opts){.columns = "ankle_angle"};
    rc = so_compare(A, B, &o, &r, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "in neither file"), "unknown column: %s", err.msg);
    so_motion *C = table(10, 0.0, 0.1, "pelvis_tx", "lumbar_extension", 0, 1, 1);
    snprintf(C->path, sizeof C->path, "C.mot");
    rc = so_compare(A, C, NULL, &r, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "no column in common"), "no common column: %s",
           err.msg);
    so_motion_free(C);
    so_motion_free(A);
    so_motion_free(B);
    return tap_done();
}
