/* Planar spatial algebra (Featherstone 2008, sec. 2.16) shared by the
 * planar algorithms (planar_t.h) and their tangent (tangent.c): a motion
 * or force vector is (angular z; linear x, y), a Plucker transform
 * (cos, sin, rx, ry), a rigid-body inertia (m, cx, cy, Izz).
 * Template: SO_T, SO_DATA as in the other *_t.h files. */

static inline void pl_link_inertia(const so_model *m, int i, so_prbi *I)
{
    I->m = m->link_mass[i];
    I->cx = m->link_com[i][0];
    I->cy = m->link_com[i][1];
    I->Ic = m->link_icom[i][8];
}

/* parent -> child motion transform */
static inline void pl_xm(SO_T c, SO_T s, SO_T rx, SO_T ry, const SO_T m[3], SO_T out[3])
{
    SO_T wx = m[1] - ry * m[0], wy = m[2] + rx * m[0];
    out[0] = m[0];
    out[1] = c * wx + s * wy;
    out[2] = -s * wx + c * wy;
}

/* child -> parent force transform */
static inline void pl_xft(SO_T c, SO_T s, SO_T rx, SO_T ry, const SO_T f[3], SO_T out[3])
{
    SO_T fx = c * f[1] - s * f[2], fy = s * f[1] + c * f[2];
    out[0] = f[0] + rx * fy - ry * fx;
    out[1] = fx;
    out[2] = fy;
}

static inline void pl_imul(const so_prbi *I, const SO_T v[3], SO_T f[3])
{
    SO_T hx = I->m * (v[1] - v[0] * I->cy), hy = I->m * (v[2] + v[0] * I->cx);
    f[0] = I->Ic * v[0] + I->cx * hy - I->cy * hx;
    f[1] = hx;
    f[2] = hy;
}

static inline void pl_subspace(const so_model *m, int i, SO_T S[3])
{
    const double *ax = m->dof_axis[i];
    if (m->dof_kind[i] == SO_AXIS_ROT) { S[0] = ax[2]; S[1] = 0.0; S[2] = 0.0; }
    else { S[0] = 0.0; S[1] = ax[0]; S[2] = ax[1]; }
}

/* the spatial cross products of Featherstone 2008, ch. 2, in the planar
 * coordinates of sec. 2.16: v x m on motion vectors (crm) and v x* f on
 * force vectors (crf = -crm^T) */
static inline void pl_crm(const SO_T v[3], const SO_T m[3], SO_T out[3])
{
    out[0] = 0.0;
    out[1] = v[2] * m[0] - v[0] * m[2];
    out[2] = v[0] * m[1] - v[1] * m[0];
}

static inline void pl_crf(const SO_T v[3], const SO_T f[3], SO_T out[3])
{
    out[0] = v[1] * f[2] - v[2] * f[1];
    out[1] = -v[0] * f[2];
    out[2] = v[0] * f[1];
}
