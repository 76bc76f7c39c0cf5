/* Task "track": forward dynamics with inverse-dynamics feedforward and
 * computed-torque feedback, as swingopt track. */
#include "problem_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "consistent|sampled", 1,
     "feedforward: inverse dynamics at every step (default consistent) or at the samples"},
    {"prescribe", "LIST", 1, "coordinates that follow the data exactly (default none)"},
    {"bandwidth", "HZ", 1, "natural frequency of the error dynamics (default 10 Hz; 0 = no feedback)"},
    {"damping", "ZETA", 1, "damping ratio (default 1)"},
    {"gains", "KP,KD", 1, "gains on the acceleration, 1/s^2 and 1/s (instead of bandwidth)"},
    {"init-vel-offset", "NAME=DEG_S,...", 1, "added to the initial speeds, deg/s (m/s for tx, ty)"},
    {"rtol", "X", 1, "CVODES relative tolerance (default 1e-8)"},
    {"atol", "X", 1, "CVODES absolute tolerance (default 1e-10)"},
    {"max-steps", "N", 1, "CVODES step limit (default 200000)"},
    SO_OUTPUT_ROWS("the tracked q, u, udot and total <q>_torque"),
};

static const char *const metrics[] = {
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "feedback_torque_rms_nm.hip_angle", "feedback_torque_rms_nm.knee_angle",
    "feedback_torque_rms_nm.ankle_angle",
    "torque_rms_nm.hip_angle", "torque_rms_nm.knee_angle", "torque_rms_nm.ankle_angle",
    "feedback_share.hip_angle", "feedback_share.knee_angle", "feedback_share.ankle_angle",
    "steps", "rhs_evaluations",
};

static void defaults(so_problem *p)
{
    so_track_defaults(&p->trk);
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    const so_model *m = p->m;
    so_track_opts *o = &p->trk;
    int rc = SO_OK;
    if (!strcmp(key, "torques")) {
        static const char *const names[2] = {"consistent", "sampled"};
        int k = 0;
        if (!(rc = so_opt_choice(v, key, file, line, names, 2, &k, err)))
            o->feedforward = k ? SO_DRIVE_SAMPLED : SO_DRIVE_CONSISTENT;
    } else if (!strcmp(key, "prescribe")) {
        rc = so_opt_dofs(m, v, key, file, line, o->prescribed, err);
    } else if (!strcmp(key, "bandwidth")) {
        if (!(rc = so_opt_double(v, key, file, line, &o->bandwidth_hz, err)) && o->bandwidth_hz < 0)
            rc = so_error_at(err, SO_EINPUT, file, line, "bandwidth must be >= 0 Hz");
        p->trk_bw_set = 1;
    } else if (!strcmp(key, "damping")) {
        if (!(rc = so_opt_double(v, key, file, line, &o->damping, err)) && !(o->damping > 0))
            rc = so_error_at(err, SO_EINPUT, file, line, "damping must be positive");
        p->trk_damp_set = 1;
    } else if (!strcmp(key, "gains")) {
        char buf[SO_VALUE_MAX];
        snprintf(buf, sizeof buf, "%s", v);
        char *comma = strchr(buf, ',');
        if (!comma) return so_error_at(err, SO_EINPUT, file, line, "gains: '%s' is not KP,KD", v);
        *comma = '\0';
        if ((rc = so_opt_double(buf, key, file, line, &o->kp, err))) return rc;
        if ((rc = so_opt_double(comma + 1, key, file, line, &o->kd, err))) return rc;
        if (o->kp < 0 || o->kd < 0)
            return so_error_at(err, SO_EINPUT, file, line, "gains: KP and KD must be >= 0");
        o->gains_set = 1;
    } else if (!strcmp(key, "init-vel-offset")) {
        int setm[SO_MAX_DOF] = {0};
        double val[SO_MAX_DOF] = {0};
        if (!(rc = so_opt_dof_values(m, v, key, file, line, 1, setm, val, err)))
            for (int i = 0; i < m->ndof; i++)
                if (setm[i]) o->init_u_offset[i] = val[i];
    } else if (so_opt_integrator(key, v, file, line, &o->rtol, &o->atol, &o->max_steps, &rc, err)) {
        /* rtol, atol, max-steps */
    } else {
        rc = so_error_at(err, SO_EINPUT, file, line, "[track] unhandled key '%s'", key);
    }
    return rc;
}

static int finish(so_problem *p, so_error *err)
{
    const so_track_opts *o = &p->trk;
    if (o->gains_set && (p->trk_bw_set || p->trk_damp_set))
        return so_error_at(err, SO_EINPUT, p->file, 0,
                           "[track] give either gains or bandwidth/damping, not both");
    for (int i = 0; i < p->m->ndof; i++)
        if (o->init_u_offset[i] != 0 && o->prescribed[i])
            return so_error_at(err, SO_EINPUT, p->file, 0,
                               "[track] init-vel-offset: '%s' is prescribed, its speed comes from "
                               "the data", p->m->dof_name[i]);
    return SO_OK;
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    so_track_result res;
    memset(&res, 0, sizeof res);
    int rc = so_track(m, p->s, &p->trk, &res, err);
    if (rc) {
        r->state = SO_RUN_FAILED;
        so_track_result_free(&res);
        return rc;
    }
    const double deg = 180.0 / M_PI;
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        if (i < 0) continue;
        double s = m->dof_kind[i] == SO_AXIS_ROT ? deg : 1.0;
        r->metric[j] = res.rms_err[i] * s;
        r->metric[3 + j] = res.max_err[i] * s;
        r->metric[6 + j] = res.fb_rms[i];
        r->metric[9 + j] = res.tau_rms[i];
        r->metric[12 + j] = res.fb_share[i];
    }
    r->metric[15] = (double)res.sim.steps;
    r->metric[16] = (double)res.sim.rhs_evals;
    if (want_motion) {
        r->motion = so_sim_motion(m, &res.sim, "track_swing");
        if (!r->motion) rc = so_error_set(err, SO_ENUMERIC, "out of memory");
    }
    so_track_result_free(&res);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

const so_task_def so_task_track_def = {
    SO_TASK_TRACK, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
