/* Passive joint moments: exponential stops beyond joint limits plus
 * damping.  Model, constants and sources in swingopt/ligament.h. */
#include "swingopt/ligament.h"
#include "swingopt/options.h"

#include <math.h>
#include <string.h>

int so_ligament_knee_default(const so_model *m, so_ligament *l, so_error *err)
{
    memset(l, 0, sizeof *l);
    l->dof = so_model_dof(m, "knee_angle");
    if (l->dof < 0)
        return so_error_set(err, SO_EINPUT, "%s: the model has no knee_angle coordinate for the knee ligament",
                            m->source);
    /* Falisse et al. 2019 (J R Soc Interface 16:20190402), knee_angle
     * coefficients (from Anderson's 1999 dissertation); see ligament.h */
    l->k_upper = 6.09;
    l->s_upper = 33.94;
    l->upper = 0.13;
    l->k_lower = 11.03;
    l->s_lower = 11.33;
    l->lower = -2.4;
    l->damping = 0.1;
    return SO_OK;
}

int so_ligament_knee_riener(const so_model *m, so_ligament *l, so_error *err)
{
    int rc = so_ligament_knee_default(m, l, err);
    if (rc) return rc;
    /* Riener & Edrich 1999 (J Biomech 32:539-544), knee term
     * exp(2.220 - 0.150 phi_K), phi_K flexion in degrees = -q * 180/pi */
    l->k_upper = exp(2.220);
    l->s_upper = 0.150 * 180.0 / M_PI;
    l->upper = 0.0;
    l->k_lower = 0.0;
    l->damping = 0.0;
    return SO_OK;
}

int so_ligament_check(const so_model *m, const so_ligament *l, so_error *err)
{
    if (l->dof < 0 || l->dof >= m->ndof)
        return so_error_set(err, SO_EINPUT, "ligament: coordinate index %d is not in the model", l->dof);
    const char *name = m->dof_name[l->dof];
    const double v[7] = {l->k_upper, l->s_upper, l->upper, l->k_lower, l->s_lower, l->lower, l->damping};
    static const char *const field[7] = {"k_upper", "s_upper", "upper", "k_lower",
                                         "s_lower", "lower", "damping"};
    for (int i = 0; i < 7; i++)
        if (!isfinite(v[i]))
            return so_error_set(err, SO_EINPUT, "ligament at %s: %s is not finite", name, field[i]);
    if (l->k_upper < 0 || l->k_lower < 0)
        return so_error_set(err, SO_EINPUT, "ligament at %s: limit moments must be >= 0 N m (got %g, %g)",
                            name, l->k_upper, l->k_lower);
    if ((l->k_upper > 0 && !(l->s_upper > 0)) || (l->k_lower > 0 && !(l->s_lower > 0)))
        return so_error_set(err, SO_EINPUT, "ligament at %s: exponential rates must be > 0 /rad (got %g, %g)",
                            name, l->s_upper, l->s_lower);
    if (l->damping < 0)
        return so_error_set(err, SO_EINPUT, "ligament at %s: damping must be >= 0 N m s/rad (got %g)", name,
                            l->damping);
    if (l->k_upper > 0 && l->k_lower > 0 && !(l->upper > l->lower))
        return so_error_set(err, SO_EINPUT, "ligament at %s: upper limit %g rad must exceed lower limit %g rad",
                            name, l->upper, l->lower);
    return SO_OK;
}

double so_ligament_torque(const so_ligament *l, double q, double u, double *dq, double *du)
{
    double tau = -l->damping * u, dtq = 0.0;
    if (l->k_upper > 0) {
        double e = l->k_upper * exp(l->s_upper * (q - l->upper));
        tau -= e;
        dtq -= l->s_upper * e;
    }
    if (l->k_lower > 0) {
        double e = l->k_lower * exp(-l->s_lower * (q - l->lower));
        tau += e;
        dtq -= l->s_lower * e;
    }
    if (dq) *dq = dtq;
    if (du) *du = -l->damping;
    return tau;
}

int so_ligament_extra(double t, const double *q, const double *u, double *tau, double *dtau_dq,
                      double *dtau_du, void *user)
{
    (void)t;
    const so_ligaments *set = user;
    for (int k = 0; k < set->n; k++) {
        const so_ligament *l = &set->lig[k];
        int i = l->dof;
        double dq, du;
        tau[i] += so_ligament_torque(l, q[i], u[i], &dq, &du);
        if (dtau_dq) dtau_dq[i * set->ndof + i] += dq;
        if (dtau_du) dtau_du[i * set->ndof + i] += du;
    }
    return 0;
}

/* ---- options ----------------------------------------------------------- */

static const char *const lig_keys[4] = {"ligament-k", "ligament-shape", "ligament-limit",
                                        "ligament-damping"};

int so_ligament_is_key(const char *key)
{
    return !strncmp(key, "ligament", 8);
}

int so_ligament_option(so_ligament_spec *s, const char *key, const char *value, const char *file,
                       int line, so_error *err)
{
    if (!strcmp(key, "ligament")) {
        static const char *const kinds[2] = {"none", "knee"};
        return so_opt_choice(value, key, file, line, kinds, 2, &s->knee, err);
    }
    if (!strcmp(key, "ligament-model")) {
        static const char *const models[2] = {"anderson", "riener"};
        return so_opt_choice(value, key, file, line, models, 2, &s->model, err);
    }
    for (int i = 0; i < 4; i++)
        if (!strcmp(key, lig_keys[i])) {
            int rc = so_opt_double(value, key, file, line, &s->v[i], err);
            if (rc) return rc;
            s->set[i] = 1;
            return SO_OK;
        }
    return so_error_at(err, SO_EINPUT, file, line, "%s: not a ligament option", key);
}

int so_ligament_build(const so_model *m, const so_ligament_spec *s, so_ligaments *out, const char *file,
                      so_error *err)
{
    memset(out, 0, sizeof *out);
    int any_set = s->model != 0;
    for (int i = 0; i < 4; i++) any_set |= s->set[i];
    if (!s->knee) {
        if (any_set)
            return so_error_at(err, SO_EINPUT, file, 0,
                               "ligament-k/-shape/-limit/-damping and -model need ligament = knee");
        return SO_OK;
    }
    so_ligament l;
    so_error e2 = {0};
    int rc = s->model == 0 ? so_ligament_knee_default(m, &l, &e2) : so_ligament_knee_riener(m, &l, &e2);
    if (rc) return so_error_at(err, SO_EINPUT, file, 0, "ligament: %s", e2.msg);
    if (s->set[0]) l.k_upper = s->v[0];
    if (s->set[1]) l.s_upper = s->v[1];
    if (s->set[2]) l.upper = s->v[2] * M_PI / 180.0;
    if (s->set[3]) l.damping = s->v[3];
    if (so_ligament_check(m, &l, &e2)) return so_error_at(err, SO_EINPUT, file, 0, "ligament: %s", e2.msg);
    out->n = 1;
    out->lig[0] = l;
    out->ndof = m->ndof;
    return SO_OK;
}
