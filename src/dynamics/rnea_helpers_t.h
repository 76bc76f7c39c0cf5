/* Helpers shared by the RNEA and CRBA templates. */
/* motion subspace of link i as a spatial vector (angular, linear); a
 * moving joint centre's linear part depends on q (set by the transforms) */
static inline void subspace(const so_model *m, const SO_DATA *d, int i, SO_T S[6])
{
    const double *ax = m->dof_axis[i];
    int rot = m->dof_kind[i] == SO_AXIS_ROT;
    for (int k = 0; k < 3; k++) {
        S[k] = rot ? ax[k] : 0.0;
        S[3 + k] = rot ? (m->dof_moving[i] ? d->sj[i][k] : 0.0) : ax[k];
    }
}

static inline void link_inertia(const so_model *m, int i, so_rbi *I)
{
    I->m = m->link_mass[i];
    for (int k = 0; k < 3; k++) I->c[k] = m->link_com[i][k];
    for (int k = 0; k < 9; k++) I->Ic[k] = m->link_icom[i][k];
}

