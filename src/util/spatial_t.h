/* Generic body of the small spatial algebra (Featherstone, "Rigid Body
 * Dynamics Algorithms", 2008, ch. 2), written once for a scalar type SO_T:
 * double for the dynamics, double complex for complex-step derivatives.
 * Include with SO_T and SO_RE(x) (real part) defined; see spatial.h.
 *
 * A spatial vector is six scalars: angular part first, then linear.  A
 * Plucker transform from frame A to frame B is (E, r): E rotates A
 * coordinates into B coordinates, r is B's origin in A coordinates. */
static inline void v3_cross(const SO_T a[3], const SO_T b[3], SO_T out[3])
{
    SO_T x = a[1] * b[2] - a[2] * b[1];
    SO_T y = a[2] * b[0] - a[0] * b[2];
    SO_T z = a[0] * b[1] - a[1] * b[0];
    out[0] = x; out[1] = y; out[2] = z;
}
static inline SO_T v3_dot(const SO_T a[3], const SO_T b[3])
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void v3_add(const SO_T a[3], const SO_T b[3], SO_T out[3])
{ out[0] = a[0] + b[0]; out[1] = a[1] + b[1]; out[2] = a[2] + b[2]; }
static inline void v3_sub(const SO_T a[3], const SO_T b[3], SO_T out[3])
{ out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2]; }
static inline void v3_scale(const SO_T a[3], SO_T s, SO_T out[3])
{ out[0] = a[0] * s; out[1] = a[1] * s; out[2] = a[2] * s; }
static inline void v3_copy(const SO_T a[3], SO_T out[3])
{ out[0] = a[0]; out[1] = a[1]; out[2] = a[2]; }

/* out = M a, M row-major 3x3 */
static inline void m3_mul_v(const SO_T M[9], const SO_T a[3], SO_T out[3])
{
    SO_T x = M[0] * a[0] + M[1] * a[1] + M[2] * a[2];
    SO_T y = M[3] * a[0] + M[4] * a[1] + M[5] * a[2];
    SO_T z = M[6] * a[0] + M[7] * a[1] + M[8] * a[2];
    out[0] = x; out[1] = y; out[2] = z;
}
/* out = M^T a */
static inline void m3_tmul_v(const SO_T M[9], const SO_T a[3], SO_T out[3])
{
    SO_T x = M[0] * a[0] + M[3] * a[1] + M[6] * a[2];
    SO_T y = M[1] * a[0] + M[4] * a[1] + M[7] * a[2];
    SO_T z = M[2] * a[0] + M[5] * a[1] + M[8] * a[2];
    out[0] = x; out[1] = y; out[2] = z;
}
/* out = A B */
static inline void m3_mul(const SO_T A[9], const SO_T B[9], SO_T out[9])
{
    SO_T t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    for (int k = 0; k < 9; k++) out[k] = t[k];
}
/* out = A B^T */
static inline void m3_mul_t(const SO_T A[9], const SO_T B[9], SO_T out[9])
{
    SO_T t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
    for (int k = 0; k < 9; k++) out[k] = t[k];
}
/* out = E^T I E (re-express a symmetric tensor from B coords in A coords) */
static inline void m3_congruence_t(const SO_T E[9], const SO_T I[9], SO_T out[9])
{
    SO_T IE[9], t[9];
    m3_mul(I, E, IE);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = E[i] * IE[j] + E[3 + i] * IE[3 + j] + E[6 + i] * IE[6 + j];
    for (int k = 0; k < 9; k++) out[k] = t[k];
}

/* Rotation matrix (columns = rotated axes) for angle th about unit axis a. */
static inline void rot_axis(const double a[3], SO_T s, SO_T c, SO_T R[9])
{
    SO_T k = 1.0 - c;
    R[0] = c + k * a[0] * a[0];        R[1] = k * a[0] * a[1] - s * a[2]; R[2] = k * a[0] * a[2] + s * a[1];
    R[3] = k * a[1] * a[0] + s * a[2]; R[4] = c + k * a[1] * a[1];        R[5] = k * a[1] * a[2] - s * a[0];
    R[6] = k * a[2] * a[0] - s * a[1]; R[7] = k * a[2] * a[1] + s * a[0]; R[8] = c + k * a[2] * a[2];
}

/* Motion vector from parent (A) to child (B) coordinates: X m. */
static inline void sx_motion(const SO_T E[9], const SO_T r[3], const SO_T m[6], SO_T out[6])
{
    SO_T t[3], w[3];
    v3_cross(r, m, t);                 /* r x w */
    v3_sub(m + 3, t, t);               /* v - r x w */
    m3_mul_v(E, m, w);
    m3_mul_v(E, t, out + 3);
    v3_copy(w, out);
}
/* Force vector from child (B) to parent (A) coordinates: X^T f. */
static inline void sx_force_t(const SO_T E[9], const SO_T r[3], const SO_T f[6], SO_T out[6])
{
    SO_T n[3], l[3], t[3];
    m3_tmul_v(E, f, n);
    m3_tmul_v(E, f + 3, l);
    v3_cross(r, l, t);
    out[0] = n[0] + t[0]; out[1] = n[1] + t[1]; out[2] = n[2] + t[2];
    v3_copy(l, out + 3);
}
/* v x m (motion cross product) */
static inline void s_crm(const SO_T v[6], const SO_T m[6], SO_T out[6])
{
    SO_T a[3], b[3], c[3];
    v3_cross(v, m, a);
    v3_cross(v, m + 3, b);
    v3_cross(v + 3, m, c);
    v3_copy(a, out);
    out[3] = b[0] + c[0]; out[4] = b[1] + c[1]; out[5] = b[2] + c[2];
}
/* v x* f (force cross product) */
static inline void s_crf(const SO_T v[6], const SO_T f[6], SO_T out[6])
{
    SO_T a[3], b[3], c[3];
    v3_cross(v, f, a);
    v3_cross(v + 3, f + 3, b);
    v3_cross(v, f + 3, c);
    out[0] = a[0] + b[0]; out[1] = a[1] + b[1]; out[2] = a[2] + b[2];
    v3_copy(c, out + 3);
}

/* Rigid-body inertia in a frame: mass, COM position c, inertia about COM. */
/* Planar rigid-body inertia: mass, COM (x, y), inertia about the COM's z. */
typedef struct so_prbi {
    SO_T m, cx, cy, Ic;
} so_prbi;

typedef struct so_rbi {
    SO_T m;
    SO_T c[3];
    SO_T Ic[9];
} so_rbi;

/* f = I v for spatial velocity v = (w, vo) at the frame origin. */
static inline void rbi_mul(const so_rbi *I, const SO_T v[6], SO_T f[6])
{
    SO_T wc[3], vc[3], h[3], n[3], t[3];
    v3_cross(v, I->c, wc);
    v3_add(v + 3, wc, vc);             /* velocity of the COM */
    v3_scale(vc, I->m, h);             /* linear momentum */
    m3_mul_v(I->Ic, v, n);
    v3_cross(I->c, h, t);
    f[0] = n[0] + t[0]; f[1] = n[1] + t[1]; f[2] = n[2] + t[2];
    v3_copy(h, f + 3);
}

/* acc += B, both expressed in the same frame. */
static inline void rbi_add(so_rbi *acc, const so_rbi *B)
{
    SO_T m = acc->m + B->m;
    if (SO_RE(m) <= 0.0) return;
    SO_T c[3];
    for (int k = 0; k < 3; k++) c[k] = (acc->m * acc->c[k] + B->m * B->c[k]) / m;
    SO_T I[9];
    const so_rbi *src[2] = {acc, B};
    for (int k = 0; k < 9; k++) I[k] = acc->Ic[k] + B->Ic[k];
    for (int s = 0; s < 2; s++) {
        SO_T d[3];
        v3_sub(src[s]->c, c, d);
        SO_T dd = v3_dot(d, d), ms = src[s]->m;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                I[3 * i + j] += ms * ((i == j ? dd : 0.0) - d[i] * d[j]);
    }
    acc->m = m;
    v3_copy(c, acc->c);
    for (int k = 0; k < 9; k++) acc->Ic[k] = I[k];
}

/* Express an inertia given in child coordinates in parent coordinates. */
static inline void rbi_to_parent(const SO_T E[9], const SO_T r[3], const so_rbi *B, so_rbi *out)
{
    SO_T c[3];
    m3_tmul_v(E, B->c, c);
    v3_add(c, r, out->c);
    out->m = B->m;
    m3_congruence_t(E, B->Ic, out->Ic);
}

