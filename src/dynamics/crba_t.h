/* Composite rigid body algorithm (Featherstone 2008, Table 6.2) for the
 * joint-space mass matrix; transforms already in d (template). */
SO_TLINK void so_crba(const so_model *m, SO_DATA *d, SO_T *M)
{
    const int n = m->ndof;
    /* entries between links on different branches stay zero */
    for (int k = 0; k < n * n; k++) M[k] = 0.0;
    for (int i = 0; i < n; i++) link_inertia(m, i, &d->Ic[i]);
    for (int i = n - 1; i >= 0; i--) {
        int par = m->dof_parent[i];
        if (par >= 0 && SO_RE(d->Ic[i].m) > 0.0) {
            so_rbi t;
            rbi_to_parent(d->E[i], d->r[i], &d->Ic[i], &t);
            rbi_add(&d->Ic[par], &t);
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        SO_T S[6], F[6];
        subspace(m, d, i, S);
        rbi_mul(&d->Ic[i], S, F);
        M[i * n + i] = v3_dot(S, F) + v3_dot(S + 3, F + 3);
        int j = i;
        while (m->dof_parent[j] >= 0) {
            SO_T Fp[6];
            sx_force_t(d->E[j], d->r[j], F, Fp);
            for (int k = 0; k < 6; k++) F[k] = Fp[k];
            j = m->dof_parent[j];
            subspace(m, d, j, S);
            SO_T s = v3_dot(S, F) + v3_dot(S + 3, F + 3);
            M[i * n + j] = M[j * n + i] = s;
        }
    }
}
