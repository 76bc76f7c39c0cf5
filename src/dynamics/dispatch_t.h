/* Choose the planar or the 3-D algorithms for a model (template). */
static inline void dyn_transforms(const so_model *m, SO_DATA *d, const SO_T *q)
{
    if (m->planar) so_pl_transforms(m, d, q);
    else so_joint_transforms(m, d, q);
}

static inline void dyn_rnea(const so_model *m, SO_DATA *d, const SO_T *u, const SO_T *udot, int gravity_on,
                            SO_T *tau)
{
    if (m->planar) so_pl_rnea(m, d, u, udot, gravity_on, tau);
    else so_rnea(m, d, u, udot, gravity_on, tau);
}

static inline void dyn_crba(const so_model *m, SO_DATA *d, SO_T *M)
{
    if (m->planar) so_pl_crba(m, d, NULL, M);
    else so_crba(m, d, M);
}

/* The public algorithms, written once for both instantiations (so_inverse
 * and the others in inverse.c, mass.c, forward.c; the _cs versions in
 * complex_step.c). */
static inline void dyn_inverse(const so_model *m, SO_DATA *d, const SO_T *q, const SO_T *u, const SO_T *udot,
                               SO_T *tau)
{
    dyn_transforms(m, d, q);
    dyn_rnea(m, d, u, udot, 1, tau);
}

static inline void dyn_mass_matrix(const so_model *m, SO_DATA *d, const SO_T *q, SO_T *M)
{
    dyn_transforms(m, d, q);
    dyn_crba(m, d, M);
}

static inline int dyn_forward(const so_model *m, SO_DATA *d, const SO_T *q, const SO_T *u, const SO_T *tau,
                              SO_T *udot)
{
    dyn_transforms(m, d, q);
    if (m->planar) {
        for (int i = 0; i < m->ndof; i++) d->tmp[1][i] = tau[i];
        return so_pl_aba(m, d, u, NULL, udot, d->tmp[1]);
    }
    dyn_rnea(m, d, u, NULL, 1, d->c);
    dyn_crba(m, d, d->M);
    return so_solve_forward(m, d, tau, udot);
}

static inline int dyn_mixed(const so_model *m, SO_DATA *d, const SO_T *q, const SO_T *u, const int *prescribed,
                            SO_T *udot, SO_T *tau)
{
    dyn_transforms(m, d, q);
    if (m->planar) return so_pl_aba(m, d, u, prescribed, udot, tau);
    dyn_rnea(m, d, u, NULL, 1, d->c);
    dyn_crba(m, d, d->M);
    return so_solve_mixed(m, d, prescribed, udot, tau);
}
