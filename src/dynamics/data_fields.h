/* Fields of the per-evaluation scratch, for scalar type T_ (double in
 * so_data, double complex in so_data_cs). */
#ifndef SWINGOPT_DATA_FIELDS_H
#define SWINGOPT_DATA_FIELDS_H

#define SO_DATA_FIELDS(T_, RBI_, PRBI_)                                            \
    int ndof;                                                              \
    /* parent -> link transform of each link at the last q */               \
    T_ E[SO_MAX_DOF][9];                                                   \
    T_ r[SO_MAX_DOF][3];                                                   \
    /* ground pose of each link frame */                                    \
    T_ R[SO_MAX_DOF][9];                                                   \
    T_ p[SO_MAX_DOF][3];                                                   \
    T_ v[SO_MAX_DOF][6], a[SO_MAX_DOF][6], f[SO_MAX_DOF][6];               \
    RBI_ Ic[SO_MAX_DOF];                                                   \
    T_ M[SO_MAX_DOF * SO_MAX_DOF];                                         \
    T_ L[SO_MAX_DOF * SO_MAX_DOF];                                         \
    T_ c[SO_MAX_DOF];                                                      \
    T_ tmp[4][SO_MAX_DOF];                                                 \
    /* moving joint centres: linear part of the motion subspace and the    \
     * velocity-product acceleration per unit u^2, link axes (transforms) */ \
    T_ sj[SO_MAX_DOF][3], cj[SO_MAX_DOF][3];                               \
    /* planar algebra (planar_t.h) */                                      \
    T_ pc[SO_MAX_DOF], ps[SO_MAX_DOF], pr[SO_MAX_DOF][2];                  \
    T_ pv[SO_MAX_DOF][3], pa[SO_MAX_DOF][3], pf[SO_MAX_DOF][3];            \
    PRBI_ pIc[SO_MAX_DOF];                                                 \
    T_ pIA[SO_MAX_DOF][9], ppA[SO_MAX_DOF][3], pcb[SO_MAX_DOF][3];         \
    T_ pU[SO_MAX_DOF][3], pD[SO_MAX_DOF], puu[SO_MAX_DOF];                 \
    T_ pUx[SO_MAX_DOF][3], puc[SO_MAX_DOF];

#endif
