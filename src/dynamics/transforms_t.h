/* Joint transforms of every link for coordinates q (template: SO_T, SO_SIN, SO_COS,
 * SO_DATA, SO_TLINK defined by the including file). */
SO_TLINK void so_joint_transforms(const so_model *m, SO_DATA *d, const SO_T *q)
{
    for (int i = 0; i < m->ndof; i++) {
        const double *ax = m->dof_axis[i];
        SO_T *E = d->E[i];
        if (m->dof_kind[i] == SO_AXIS_ROT) {
            SO_T R[9];
            rot_axis(ax, SO_SIN(q[i]), SO_COS(q[i]), R);
            /* E = R^T : parent coordinates -> link coordinates */
            E[0] = R[0]; E[1] = R[3]; E[2] = R[6];
            E[3] = R[1]; E[4] = R[4]; E[5] = R[7];
            E[6] = R[2]; E[7] = R[5]; E[8] = R[8];
            for (int k = 0; k < 3; k++) d->r[i][k] = m->dof_offset[i][k];
        } else {
            for (int k = 0; k < 9; k++) E[k] = 0.0;
            E[0] = E[4] = E[8] = 1.0;
            for (int k = 0; k < 3; k++) d->r[i][k] = m->dof_offset[i][k] + ax[k] * q[i];
        }
    }
}
