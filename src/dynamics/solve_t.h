/* Cholesky factorisation and the forward / mixed solves, given M and c in d
 * (template).  For the complex instantiation this is the plain (not
 * Hermitian) factorisation that complex-step differentiation needs. */
SO_TLINK int so_chol(SO_T *A, int n, int lda)
{
    for (int j = 0; j < n; j++) {
        SO_T s = A[j * lda + j];
        for (int k = 0; k < j; k++) s -= A[j * lda + k] * A[j * lda + k];
        if (!(SO_RE(s) > 0.0)) return j + 1;
        SO_T l = SO_SQRT(s);
        A[j * lda + j] = l;
        for (int i = j + 1; i < n; i++) {
            SO_T t = A[i * lda + j];
            for (int k = 0; k < j; k++) t -= A[i * lda + k] * A[j * lda + k];
            A[i * lda + j] = t / l;
        }
    }
    return 0;
}

SO_TLINK void so_chol_solve(const SO_T *L, int n, int lda, SO_T *b)
{
    for (int i = 0; i < n; i++) {
        SO_T s = b[i];
        for (int k = 0; k < i; k++) s -= L[i * lda + k] * b[k];
        b[i] = s / L[i * lda + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        SO_T s = b[i];
        for (int k = i + 1; k < n; k++) s -= L[k * lda + i] * b[k];
        b[i] = s / L[i * lda + i];
    }
}

SO_TLINK int so_solve_forward(const so_model *m, SO_DATA *d, const SO_T *tau, SO_T *udot)
{
    const int n = m->ndof;
    for (int i = 0; i < n * n; i++) d->L[i] = d->M[i];
    if (so_chol(d->L, n, n)) return SO_ENUMERIC;
    for (int i = 0; i < n; i++) udot[i] = tau[i] - d->c[i];
    so_chol_solve(d->L, n, n, udot);
    return SO_OK;
}

SO_TLINK int so_solve_mixed(const so_model *m, SO_DATA *d, const int *prescribed, SO_T *udot, SO_T *tau)
{
    const int n = m->ndof;
    int fi[SO_MAX_DOF], nf = 0;
    for (int i = 0; i < n; i++)
        if (!prescribed[i]) fi[nf++] = i;
    /* M_FF x = tau_F - c_F - M_FP udot_P */
    SO_T *rhs = d->tmp[0];
    for (int a = 0; a < nf; a++) {
        int i = fi[a];
        SO_T s = tau[i] - d->c[i];
        for (int j = 0; j < n; j++)
            if (prescribed[j]) s -= d->M[i * n + j] * udot[j];
        rhs[a] = s;
        for (int b = 0; b < nf; b++) d->L[a * nf + b] = d->M[i * n + fi[b]];
    }
    if (nf > 0) {
        if (so_chol(d->L, nf, nf)) return SO_ENUMERIC;
        so_chol_solve(d->L, nf, nf, rhs);
        for (int a = 0; a < nf; a++) udot[fi[a]] = rhs[a];
    }
    /* generalized forces needed at the prescribed coordinates */
    for (int i = 0; i < n; i++) {
        if (!prescribed[i]) continue;
        SO_T s = d->c[i];
        for (int j = 0; j < n; j++) s += d->M[i * n + j] * udot[j];
        tau[i] = s;
    }
    return SO_OK;
}
