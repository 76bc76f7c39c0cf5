/* Building a problem from the entries of a problem file: the model (file,
 * scaled subject, body changes), the data, the task's options; and running
 * it. */
#include "problem_internal.h"
#include "swingopt/options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const problem_keys[] = {"task", "model", "data", "side", "map"};

static int known_section(const char *s)
{
    so_task t;
    return !strcmp(s, "problem") || !strcmp(s, "model") || !strcmp(s, "sweep") ||
           !strcmp(s, "plot") || so_task_from_name(s, &t) == 0;
}

static int key_in_table(so_task t, const char *key)
{
    const so_task_option *o = so_task_option_find(t, key);
    return o && (o->where & SO_OPT_INI);
}

static int unknown_key(so_task t, const so_entry *e, so_error *err)
{
    const so_task_option *o;
    int n = so_task_options(t, &o);
    char list[1400] = "";
    for (int i = 0; i < n; i++) {
        if (!(o[i].where & SO_OPT_INI)) continue;
        if (list[0]) strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, o[i].key, sizeof list - strlen(list) - 3);
    }
    return so_error_at(err, SO_EINPUT, e->file, e->line, "[%s] unknown key '%s' (keys: %s)",
                       e->section, e->key, list);
}

/* The substituted value of an entry. */
static int value_of(const so_entry *e, const so_vars *v, char *out, so_error *err)
{
    return so_subst(e->value, v, out, SO_VALUE_MAX, e->file, e->line, NULL, err);
}

static const char *const change_keys[SO_CHANGE_COUNT] = {"mass", "mass-scale", "inertia-scale",
                                                         "izz", "added-mass"};

static int model_spec(const so_ptext *t, const so_vars *v, so_model_spec *s, const char **mfile,
                      int *mline, so_error *err)
{
    memset(s, 0, sizeof *s);
    char val[SO_VALUE_MAX];
    int rc;
    const so_entry *me = so_ptext_find(t, "problem", "model");
    if (me) {
        if ((rc = value_of(me, v, val, err))) return rc;
        if (strcmp(val, "builtin") && strcmp(val, "default")) snprintf(s->file, sizeof s->file, "%s", val);
        *mfile = me->file;
        *mline = me->line;
    }
    int have_mass = 0, have_height = 0;
    s->mass = 75.0;
    s->height = 1.77;
    for (int i = 0; i < t->n; i++) {
        const so_entry *e = &t->e[i];
        if (strcmp(e->section, "model")) continue;
        if ((rc = value_of(e, v, val, err))) return rc;
        if (!strcmp(e->key, "mass") || !strcmp(e->key, "height")) {
            double x;
            if ((rc = so_opt_double(val, e->key, e->file, e->line, &x, err))) return rc;
            /* the ranges are checked by so_model_scaled_text */
            if (!strcmp(e->key, "mass")) {
                s->mass = x;
                have_mass = 1;
            } else {
                s->height = x;
                have_height = 1;
            }
            if (!*mfile) { *mfile = e->file; *mline = e->line; }
            continue;
        }
        const char *dot = strchr(e->key, '.');
        if (!dot || dot == e->key)
            return so_error_at(err, SO_EINPUT, e->file, e->line,
                               "[model] unknown key '%s' (mass, height, or BODY.CHANGE with "
                               "CHANGE one of mass, mass-scale, inertia-scale, izz, added-mass, "
                               "added-mass-at)", e->key);
        char body[SO_NAME_LEN];
        size_t lb = (size_t)(dot - e->key);
        if (lb >= sizeof body)
            return so_error_at(err, SO_EINPUT, e->file, e->line, "body name too long");
        memcpy(body, e->key, lb);
        body[lb] = '\0';
        const char *what = dot + 1;
        int at = !strcmp(what, "added-mass-at");
        int kind = -1;
        for (int k = 0; k < SO_CHANGE_COUNT; k++)
            if (!strcmp(what, change_keys[k])) kind = k;
        if (at) kind = SO_CHANGE_ADDED_MASS;
        if (kind < 0)
            return so_error_at(err, SO_EINPUT, e->file, e->line,
                               "[model] %s: unknown change '%s' (mass, mass-scale, inertia-scale, "
                               "izz, added-mass, added-mass-at)", e->key, what);
        /* added-mass and added-mass-at of one body are one change */
        int idx = -1;
        if (kind == SO_CHANGE_ADDED_MASS)
            for (int k = 0; k < s->nchange; k++)
                if (s->change[k].kind == SO_CHANGE_ADDED_MASS && !strcmp(s->change_name[k], body))
                    idx = k;
        if (idx < 0) {
            if (s->nchange == 64)
                return so_error_at(err, SO_EINPUT, e->file, e->line, "too many model changes (64)");
            idx = s->nchange++;
            memset(&s->change[idx], 0, sizeof s->change[idx]);
            s->change[idx].kind = (so_body_change_kind)kind;
            s->change[idx].body = -1;
            snprintf(s->change_name[idx], SO_NAME_LEN, "%s", body);
            s->where_file[idx] = e->file;
            s->where_line[idx] = e->line;
        }
        if (at) {
            double p[3];
            char *end = val;
            for (int k = 0; k < 3; k++) {
                char *next;
                p[k] = so_strtod(end, &next);
                if (next == end || !isfinite(p[k]))
                    return so_error_at(err, SO_EINPUT, e->file, e->line,
                                       "%s: expected three numbers X Y Z (m), not '%s'", e->key, val);
                end = next;
            }
            while (*end == ' ' || *end == '\t') end++;
            if (*end)
                return so_error_at(err, SO_EINPUT, e->file, e->line,
                                   "%s: expected three numbers X Y Z (m), not '%s'", e->key, val);
            memcpy(s->change[idx].at, p, sizeof p);
        } else {
            if ((rc = so_opt_double(val, e->key, e->file, e->line, &s->change[idx].value, err)))
                return rc;
        }
    }
    if (have_mass || have_height) {
        if (s->file[0])
            return so_error_at(err, SO_EINPUT, me->file, me->line,
                               "give either [problem] model = FILE or [model] mass/height (a "
                               "scaled subject), not both");
        s->scaled = 1;
    }
    return SO_OK;
}

#define KNOWN_SECTIONS "problem, model, a task: inverse, forward, passive, track, collocate, prepare; or sweep, plot"

/* Every section is known, empty or not (named at its header's line: a
 * misspelt [pasive] would otherwise leave its keys unused, or go unseen
 * when empty), and so is every key of [problem] and of the task sections.
 * A section of another task than the problem's is allowed: one file may
 * hold the settings of several tasks. */
static int check_keys(const so_ptext *t, so_error *err)
{
    for (int i = 0; i < t->nsec; i++)
        if (!known_section(t->sec[i].name))
            return so_error_at(err, SO_EINPUT, t->sec[i].file, t->sec[i].line,
                               "unknown section [%s] (" KNOWN_SECTIONS ")", t->sec[i].name);
    for (int i = 0; i < t->n; i++) {
        const so_entry *e = &t->e[i];
        if (!known_section(e->section)) /* --set SECTION.KEY=VALUE */
            return so_error_at(err, SO_EINPUT, e->file, e->line,
                               "unknown section [%s] (" KNOWN_SECTIONS ")", e->section);
        if (!strcmp(e->section, "problem")) {
            int ok = 0;
            for (size_t k = 0; k < sizeof problem_keys / sizeof *problem_keys; k++)
                ok |= !strcmp(e->key, problem_keys[k]);
            if (!ok)
                return so_error_at(err, SO_EINPUT, e->file, e->line,
                                   "[problem] unknown key '%s' (task, model, data, side, map)", e->key);
        }
        so_task tt;
        if (so_task_from_name(e->section, &tt) == 0 && !key_in_table(tt, e->key))
            return unknown_key(tt, e, err);
    }
    return SO_OK;
}

/* The task kind: task_override if >= 0, else [problem] task (*te, NULL if absent). */
static int task_kind(const so_ptext *t, int task_override, const char *pfile, so_task *task,
                     const so_entry **te, so_error *err)
{
    *te = so_ptext_find(t, "problem", "task");
    if (task_override >= 0) {
        *task = (so_task)task_override;
        return SO_OK;
    }
    if (!*te)
        return so_error_at(err, SO_EINPUT, pfile, 0,
                           "no task: add [problem] task = inverse, forward, passive, track, "
                           "collocate or prepare");
    if (so_has_ref((*te)->value))
        return so_error_at(err, SO_EINPUT, (*te)->file, (*te)->line,
                           "the task cannot be a sweep parameter");
    if (so_task_from_name((*te)->value, task))
        return so_error_at(err, SO_EINPUT, (*te)->file, (*te)->line,
                           "task '%s' is not one of inverse, forward, passive, track, collocate, "
                           "prepare",
                           (*te)->value);
    return SO_OK;
}

/* p->m from the model spec ([problem] model or [model]), through the resources. */
static int problem_model(const so_ptext *t, const so_vars *v, so_resources *res, so_problem *p,
                         so_error *err)
{
    char val[SO_VALUE_MAX];
    int rc;
    so_model_spec *spec = malloc(sizeof *spec);
    const char *mfile = NULL;
    int mline = 0;
    if (!spec) return so_error_set(err, SO_EENV, "out of memory");
    if ((rc = model_spec(t, v, spec, &mfile, &mline, err))) { free(spec); return rc; }
    { /* the leg of an .osim model (the side is checked with the data below) */
        const so_entry *sde = so_ptext_find(t, "problem", "side");
        spec->side = 0;
        if (sde && !value_of(sde, v, val, NULL) && (!strcmp(val, "r") || !strcmp(val, "l")))
            spec->side = val[0];
    }
    p->m = so_res_model(res, spec, mfile ? mfile : p->file, mline, err);
    free(spec);
    if (!p->m) return err && err->code ? err->code : SO_EINPUT;
    return SO_OK;
}

/* [problem] data, side and map: p->s for a task that reads the swing, else p->none.ndof;
   *side and map[SO_VALUE_MAX] are returned for the task. */
static int problem_data(const so_ptext *t, const so_vars *v, so_resources *res, so_problem *p,
                        char *side, char *map, so_error *err)
{
    char val[SO_VALUE_MAX], data[SO_VALUE_MAX] = "";
    int rc;
    *side = 0;
    map[0] = '\0';
    const so_entry *de = so_ptext_find(t, "problem", "data");
    const so_entry *se = so_ptext_find(t, "problem", "side");
    const so_entry *ae = so_ptext_find(t, "problem", "map");
    if (de && (rc = value_of(de, v, data, err))) return rc;
    if (ae && (rc = value_of(ae, v, map, err))) return rc;
    if (se) {
        if ((rc = value_of(se, v, val, err))) return rc;
        if (strcmp(val, "r") && strcmp(val, "l"))
            return so_error_at(err, SO_EINPUT, se->file, se->line, "side must be r or l, not '%s'", val);
        *side = val[0];
    }
    if (!strcmp(data, "builtin") || !strcmp(data, "default")) data[0] = '\0';
    const char *wf = de ? de->file : p->file;
    int wl = de ? de->line : 0;
    if (!so_task_reads_swing(p->task)) {
        /* the task's options name its files; the map is its column overrides */
        if (de)
            return so_error_at(err, SO_EINPUT, de->file, de->line,
                               "[problem] data: task %s reads its own data (see --keys %s)",
                               so_task_name(p->task), so_task_name(p->task));
        p->none.ndof = p->m->ndof;
    } else {
        p->s = so_res_swing(res, p->m, data[0] ? data : NULL, *side, map, wf, wl, err);
        if (!p->s) return err && err->code ? err->code : SO_EINPUT;
    }
    return SO_OK;
}

/* p->spec: the task created on the model and swing, given its section's options, checked. */
static int problem_task(const so_ptext *t, const so_vars *v, so_problem *p, char side,
                        const char *map, so_error *err)
{
    char val[SO_VALUE_MAX];
    int rc;
    so_task task = p->task;
    p->spec = so_task_create(task, p->m, p->s, err);
    if (!p->spec) {
        if (err && err->code == SO_EINPUT && !strstr(err->msg, p->file)) {
            so_error e = *err;
            so_error_at(err, SO_EINPUT, p->file, 0, "%s", e.msg);
        }
        return err && err->code ? err->code : SO_EINPUT;
    }
    so_task_set_side(p->spec, side);
    if (!p->s && (rc = so_task_set_map(p->spec, map[0] ? map : NULL, err))) return rc;
    for (int i = 0; i < t->n; i++) {
        const so_entry *e = &t->e[i];
        if (strcmp(e->section, so_task_name(task))) continue;
        if ((rc = value_of(e, v, val, err))) return rc;
        if ((rc = so_task_set(p->spec, e->key, val, e->file, e->line, err))) return rc;
    }
    if ((rc = so_task_check(p->spec, p->file, err))) return rc;
    /* the files read, checked against the outputs by so_task_run */
    for (int i = 0; i < t->nfiles && i < 4; i++)
        if ((rc = so_task_add_input(p->spec, t->files[i], "the problem file", err))) return rc;
    static const char *const keys[2] = {"model", "data"};
    for (int i = 0; i < 2; i++) {
        const so_entry *fe = so_ptext_find(t, "problem", keys[i]);
        if (fe && !value_of(fe, v, val, NULL) && strcmp(val, "builtin") && strcmp(val, "default") &&
            (rc = so_task_add_input(p->spec, val, keys[i], err)))
            return rc;
    }
    if (!p->s) {
        const char *key = so_task_data_key(task);
        const so_entry *ke = key ? so_ptext_find(t, so_task_name(task), key) : NULL;
        if (ke && (rc = value_of(ke, v, val, err))) return rc;
        snprintf(p->none.source, sizeof p->none.source, "%s", ke ? val : "");
    }
    return SO_OK;
}

/* The outputs the task section names, and those of the command line
 * (outputs: out, summary, plot, each NULL when not given; they win over
 * the section's), against the files the problem reads, before the model
 * or the data are parsed (the same check so_task_run makes; the values are
 * checked by problem_task and by the caller). */
static const char *const output_keys[3] = {"out", "summary", "plot"};

static int plan_early(const so_ptext *t, const so_vars *v, so_task task, const char *const *outputs,
                      so_error *err)
{
    so_task_spec *pl = so_task_create_plan(task, err);
    if (!pl) return err && err->code ? err->code : SO_EENV;
    char val[SO_VALUE_MAX];
    int rc = SO_OK;
    for (int i = 0; i < t->n; i++)
        if (!strcmp(t->e[i].section, so_task_name(task)) && !value_of(&t->e[i], v, val, NULL))
            (void)so_task_set(pl, t->e[i].key, val, NULL, 0, NULL);
    for (int i = 0; outputs && i < 3; i++)
        if (outputs[i]) (void)so_task_set(pl, output_keys[i], outputs[i], NULL, 0, NULL);
    for (int i = 0; !rc && i < t->nfiles && i < 4; i++) rc = so_task_add_input(pl, t->files[i], "the problem file", err);
    static const char *const keys[2] = {"model", "data"};
    for (int i = 0; !rc && i < 2; i++) {
        const so_entry *fe = so_ptext_find(t, "problem", keys[i]);
        if (fe && !value_of(fe, v, val, NULL) && strcmp(val, "builtin") && strcmp(val, "default"))
            rc = so_task_add_input(pl, val, keys[i], err);
    }
    if (!rc) rc = so_task_check_outputs(pl, err);
    so_task_free(pl);
    return rc;
}

static int problem_build(const so_ptext *t, const so_vars *v, so_resources *res, int task_override,
                         const char *const *outputs, so_problem **out, so_error *err)
{
    *out = NULL;
    int rc;
    const char *pfile = t->n ? t->e[0].file : t->nfiles ? t->files[0] : "(problem)";
    if ((rc = check_keys(t, err))) return rc;
    so_task task;
    const so_entry *te;
    if ((rc = task_kind(t, task_override, pfile, &task, &te, err))) return rc;
    if ((rc = plan_early(t, v, task, outputs, err))) return rc;
    so_problem *p = calloc(1, sizeof *p);
    if (!p) return so_error_set(err, SO_EENV, "out of memory");
    p->task = task;
    snprintf(p->file, sizeof p->file, "%s", te ? te->file : pfile);

    char map[SO_VALUE_MAX], side;
    if ((rc = problem_model(t, v, res, p, err))) goto fail;
    if ((rc = problem_data(t, v, res, p, &side, map, err))) goto fail;
    if ((rc = problem_task(t, v, p, side, map, err))) goto fail;
    *out = p;
    return SO_OK;
fail:
    so_task_free(p->spec);
    free(p);
    return rc ? rc : SO_EINPUT;
}

int so_problem_build(const so_ptext *t, const so_vars *v, so_resources *res, int task_override,
                     so_problem **out, so_error *err)
{
    return problem_build(t, v, res, task_override, NULL, out, err);
}

int so_problem_read_outputs(const char *path, const char *const *overrides, int n,
                            const char *const outputs[3], so_problem **out, so_error *err)
{
    *out = NULL;
    so_ptext t = {0};
    int rc = so_ptext_read_file(&t, path, err);
    for (int i = 0; !rc && i < n; i++) rc = so_ptext_override(&t, overrides[i], err);
    if (!rc) {
        /* the headers: an empty [sweep] too; then --set sweep.K=V */
        for (int i = 0; !rc && i < t.nsec; i++)
            if (!strcmp(t.sec[i].name, "sweep"))
                rc = so_error_at(err, SO_EINPUT, t.sec[i].file, t.sec[i].line,
                                 "this is a sweep file ([sweep] section): run it with swingopt sweep");
        for (int i = 0; !rc && i < t.n; i++)
            if (!strcmp(t.e[i].section, "sweep"))
                rc = so_error_at(err, SO_EINPUT, t.e[i].file, t.e[i].line,
                                 "this is a sweep file ([sweep] section): run it with swingopt sweep");
    }
    so_resources *res = NULL;
    if (!rc) {
        res = so_resources_create();
        if (!res) rc = so_error_set(err, SO_EENV, "out of memory");
    }
    so_problem *p = NULL;
    if (!rc) rc = problem_build(&t, NULL, res, -1, outputs, &p, err);
    if (rc) {
        so_resources_free(res);
    } else {
        p->own = res;
        *out = p;
    }
    so_ptext_free(&t);
    return rc;
}

int so_problem_read(const char *path, const char *const *overrides, int n, so_problem **out,
                    so_error *err)
{
    return so_problem_read_outputs(path, overrides, n, NULL, out, err);
}

void so_problem_free(so_problem *p)
{
    if (!p) return;
    so_task_free(p->spec);
    so_resources_free(p->own);
    free(p);
}

so_task so_problem_task(const so_problem *p) { return p->task; }
const so_model *so_problem_model(const so_problem *p) { return p->m; }
const so_traj *so_problem_swing(const so_problem *p) { return p->s ? p->s : &p->none; }

const so_task_spec *so_problem_spec(const so_problem *p) { return p->spec; }
so_task_spec *so_problem_spec_mut(so_problem *p) { return p->spec; }

const char *so_problem_output(const so_problem *p, const char *key) { return so_task_output(p->spec, key); }

int so_problem_run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    memset(r, 0, sizeof *r);
    so_task_result *tr = NULL;
    int rc = so_task_run(p->spec, &tr, err);
    const char *const *names;
    r->nmetric = so_task_metrics_names(p->task, &names);
    for (int i = 0; i < r->nmetric; i++) r->metric[i] = NAN;
    if (!tr) {
        r->state = SO_RUN_FAILED;
        if (err) snprintf(r->note, sizeof r->note, "%.500s", err->msg);
        return rc;
    }
    /* the sweeps' three states: an interrupted point did not converge */
    r->state = so_task_state(tr) == SO_RUN_INTERRUPTED ? SO_RUN_NOT_CONVERGED : so_task_state(tr);
    snprintf(r->note, sizeof r->note, "%s", so_task_note(tr));
    r->wall_seconds = so_task_wall_seconds(tr);
    so_task_metrics(tr, r->metric);
    if (want_motion && r->state != SO_RUN_FAILED) {
        so_error e = {0};
        r->motion = so_task_motion(tr, &e);
        if (!r->motion) {
            r->state = SO_RUN_FAILED;
            rc = so_error_set(err, SO_ENUMERIC, "%s", e.msg);
        }
    }
    so_task_result_free(tr);
    return rc;
}
