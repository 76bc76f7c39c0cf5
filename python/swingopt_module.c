/* _swingopt: the CPython extension over the library's task layer
 * (include/swingopt/task.h).  Nothing here computes anything: a model is
 * so_model_load, a motion so_swing_read, a run so_task_create / so_task_set
 * (by the names of the task's option table) / so_task_check / so_task_run,
 * exactly as the command line drives them (src/cli/cli_task.c).  The Python
 * package (swingopt/__init__.py) wraps these types in Motion and Result and
 * turns keyword arguments into the option table's text values.
 *
 * Types: Model (an so_model, immutable, shared by any number of runs and
 * threads), Traj (an so_traj: a motion read from a file or made from arrays,
 * or a run's trajectory owned by that run; its arrays are read-only numpy
 * views), Run (a spec and its result; its summary, report, trajectory).
 *
 * The GIL is released while a task runs.  Ctrl-C: a run started from the
 * main thread goes to a helper thread while the main thread waits and calls
 * PyErr_CheckSignals every 20 ms (Python's own SIGINT handler, whatever it
 * is, runs there); when it raises, the run's cancel flag is set, the solver
 * stops at its next check with the best point so far, and the exception is
 * handed back to the Python layer with that result.  The module installs no
 * signal handler.  cancel_all() sets a flag every running task polls (for
 * runs in worker threads, which Python never interrupts). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "swingopt/common.h"
#include "swingopt/model.h"
#include "swingopt/motion.h"
#include "swingopt/summary.h"
#include "swingopt/swing.h"
#include "swingopt/task.h"
#include "swingopt/traj.h"

#include <errno.h>
#include <stddef.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static PyObject *InputError, *NumericalError, *SwingoptError;
static atomic_int cancel_all_flag;
static unsigned long main_thread_id;

static PyObject *raise_error(const so_error *err)
{
    /* exit status 4 of the command line (disk full, permission, out of
     * memory): Python's own OSError */
    PyErr_SetString(err->code == SO_EINPUT  ? InputError
                    : err->code == SO_EENV ? PyExc_OSError
                                           : NumericalError,
                    err->msg);
    return NULL;
}

static int side_of(const char *side, char *out)
{
    if (!side || (strcmp(side, "r") && strcmp(side, "l"))) {
        PyErr_Format(InputError, "side '%s': r or l", side ? side : "");
        return -1;
    }
    *out = side[0];
    return 0;
}

/* d[key] = v, stealing v (NULL: the error already set); -1 on failure. */
static int put(PyObject *d, const char *key, PyObject *v)
{
    int rc = v ? PyDict_SetItemString(d, key, v) : -1;
    Py_XDECREF(v);
    return rc;
}

/* ---- Model ------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD so_model *m;
} ModelObject;

static void Model_dealloc(ModelObject *self)
{
    so_model_free(self->m);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* A text field of the model; closure: its offset in so_model. */
static PyObject *Model_text(ModelObject *self, void *offset)
{
    return PyUnicode_FromString((const char *)self->m + (size_t)offset);
}
static PyObject *Model_ndof(ModelObject *self, void *c)
{
    (void)c;
    return PyLong_FromLong(self->m->ndof);
}
static PyObject *Model_total_mass(ModelObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(self->m->total_mass);
}
static PyObject *Model_gravity(ModelObject *self, void *c)
{
    (void)c;
    const double *g = self->m->gravity;
    return Py_BuildValue("(ddd)", g[0], g[1], g[2]);
}

static PyObject *Model_coordinates(ModelObject *self, void *c)
{
    (void)c;
    PyObject *t = PyTuple_New(self->m->ndof);
    for (int i = 0; t && i < self->m->ndof; i++) PyTuple_SET_ITEM(t, i, PyUnicode_FromString(self->m->dof_name[i]));
    return t;
}

static PyObject *Model_kinds(ModelObject *self, void *c)
{
    (void)c;
    PyObject *t = PyTuple_New(self->m->ndof);
    for (int i = 0; t && i < self->m->ndof; i++)
        PyTuple_SET_ITEM(t, i, PyUnicode_FromString(self->m->dof_kind[i] == SO_AXIS_ROT ? "rotation" : "translation"));
    return t;
}

static PyObject *Model_roles(ModelObject *self, void *c)
{
    (void)c;
    PyObject *d = PyDict_New();
    for (int r = SO_ROLE_NONE + 1; d && r < SO_ROLE_COUNT; r++) {
        int i = so_model_role_dof(self->m, (so_role)r);
        if (i < 0) continue;
        if (put(d, so_role_name((so_role)r), PyUnicode_FromString(self->m->dof_name[i]))) {
            Py_DECREF(d);
            return NULL;
        }
    }
    return d;
}

static PyObject *Model_bodies(ModelObject *self, void *c)
{
    (void)c;
    PyObject *t = PyTuple_New(self->m->nbody);
    for (int i = 0; t && i < self->m->nbody; i++) PyTuple_SET_ITEM(t, i, PyUnicode_FromString(self->m->body[i].name));
    return t;
}

static PyObject *Model_masses(ModelObject *self, void *c)
{
    (void)c;
    PyObject *d = PyDict_New();
    for (int i = 0; d && i < self->m->nbody; i++) {
        if (put(d, self->m->body[i].name, PyFloat_FromDouble(self->m->body[i].mass))) {
            Py_DECREF(d);
            return NULL;
        }
    }
    return d;
}

static PyObject *Model_write(ModelObject *self, PyObject *args)
{
    const char *path;
    if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
    so_error err = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = so_model_write(self->m, path, &err);
    Py_END_ALLOW_THREADS if (rc) return raise_error(&err);
    Py_RETURN_NONE;
}

static PyObject *Model_repr(ModelObject *self)
{
    return PyUnicode_FromFormat("<swingopt.Model '%s' from %s: %d coordinates, %d bodies>", self->m->name,
                                self->m->source, self->m->ndof, self->m->nbody);
}

static PyGetSetDef Model_getset[] = {
    {"name", (getter)Model_text, NULL, "the model's name (file stem)", (void *)offsetof(so_model, name)},
    {"source", (getter)Model_text, NULL, "the file it was read from, or '<builtin>'",
     (void *)offsetof(so_model, source)},
    {"note", (getter)Model_text, NULL, "the importer's notes (what an .osim import ignored, held, projected)",
     (void *)offsetof(so_model, note)},
    {"ndof", (getter)Model_ndof, NULL, "number of generalized coordinates", NULL},
    {"coordinates", (getter)Model_coordinates, NULL, "coordinate names, in the order of the arrays' columns", NULL},
    {"kinds", (getter)Model_kinds, NULL, "'rotation' (radians) or 'translation' (metres) per coordinate", NULL},
    {"roles", (getter)Model_roles, NULL, "{role: coordinate}: which coordinate is the hip, knee, ankle, pelvis_*", NULL},
    {"bodies", (getter)Model_bodies, NULL, "body names", NULL},
    {"masses", (getter)Model_masses, NULL, "{body: mass in kg}", NULL},
    {"total_mass", (getter)Model_total_mass, NULL, "total mass (kg)", NULL},
    {"gravity", (getter)Model_gravity, NULL, "gravity in the ground frame (m/s^2)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyMethodDef Model_methods[] = {
    {"write", (PyCFunction)Model_write, METH_VARARGS, "write(path): the model as an .sd file"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "swingopt.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)Model_dealloc,
    .tp_repr = (reprfunc)Model_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A four-link leg model (read-only); made by swingopt.load_model.",
    .tp_getset = Model_getset,
    .tp_methods = Model_methods,
};

static PyObject *py_load_model(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwl[] = {"path", "side", NULL};
    PyObject *path_obj = Py_None;
    const char *side_s = "r";
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|Os", kwl, &path_obj, &side_s)) return NULL;
    char side;
    if (side_of(side_s, &side)) return NULL;
    PyObject *bytes = NULL;
    if (path_obj != Py_None && !PyUnicode_FSConverter(path_obj, &bytes)) return NULL;
    const char *path = bytes ? PyBytes_AS_STRING(bytes) : NULL;
    so_error err = {0};
    so_model *m;
    Py_BEGIN_ALLOW_THREADS m = path ? so_model_load(path, side, &err) : so_model_default(&err);
    Py_END_ALLOW_THREADS Py_XDECREF(bytes);
    if (!m) return raise_error(&err);
    ModelObject *o = PyObject_New(ModelObject, &ModelType);
    if (!o) {
        so_model_free(m);
        return NULL;
    }
    o->m = m;
    return (PyObject *)o;
}

static so_model *model_of(PyObject *o)
{
    if (!PyObject_TypeCheck(o, &ModelType)) {
        PyErr_SetString(PyExc_TypeError, "expected a swingopt.Model (from swingopt.load_model)");
        return NULL;
    }
    return ((ModelObject *)o)->m;
}

/* ---- Traj -------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD so_traj *tr; /* owned (so_traj_delete) unless owner is set */
    PyObject *owner;           /* the Run whose result holds tr, or NULL */
} TrajObject;

static void Traj_dealloc(TrajObject *self)
{
    if (self->owner) Py_DECREF(self->owner);
    else so_traj_delete(self->tr);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* A read-only numpy view of rows x cols doubles at p, kept alive by self. */
static PyObject *view(TrajObject *self, double *p, int rows, int cols)
{
    if (!p) Py_RETURN_NONE;
    npy_intp dims[2] = {rows, cols};
    PyObject *a = PyArray_SimpleNewFromData(cols ? 2 : 1, dims, NPY_DOUBLE, p);
    if (!a) return NULL;
    PyArray_CLEARFLAGS((PyArrayObject *)a, NPY_ARRAY_WRITEABLE);
    Py_INCREF(self);
    if (PyArray_SetBaseObject((PyArrayObject *)a, (PyObject *)self)) {
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

static PyObject *Traj_time(TrajObject *s, void *c)
{
    (void)c;
    return view(s, s->tr->t, s->tr->n, 0);
}
/* q, u, udot or tau; closure: the array pointer's offset in so_traj. */
static PyObject *Traj_array(TrajObject *s, void *offset)
{
    return view(s, *(double **)((char *)s->tr + (size_t)offset), s->tr->n, s->tr->ndof);
}
static PyObject *Traj_source(TrajObject *s, void *c)
{
    (void)c;
    return PyUnicode_FromString(s->tr->source);
}
static PyObject *Traj_names(TrajObject *s, void *c)
{
    (void)c;
    PyObject *t = PyTuple_New(s->tr->ndof);
    for (int i = 0; t && i < s->tr->ndof; i++) PyTuple_SET_ITEM(t, i, PyUnicode_FromString(s->tr->label[i]));
    return t;
}

static PyGetSetDef Traj_getset[] = {
    {"time", (getter)Traj_time, NULL, "sample times (s), shape (rows,)", NULL},
    {"q", (getter)Traj_array, NULL, "coordinates, rows x coordinates (rad, m)", (void *)offsetof(so_traj, q)},
    {"u", (getter)Traj_array, NULL, "speeds (rad/s, m/s)", (void *)offsetof(so_traj, u)},
    {"udot", (getter)Traj_array, NULL, "accelerations (rad/s^2, m/s^2)", (void *)offsetof(so_traj, udot)},
    {"tau", (getter)Traj_array, NULL, "generalized forces (N m, N), or None", (void *)offsetof(so_traj, tau)},
    {"names", (getter)Traj_names, NULL, "coordinate names of the columns", NULL},
    {"source", (getter)Traj_source, NULL, "where it came from", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject TrajType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "swingopt._Traj",
    .tp_basicsize = sizeof(TrajObject),
    .tp_dealloc = (destructor)Traj_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A trajectory held by the library (internal: see swingopt.Motion).",
    .tp_getset = Traj_getset,
};

static PyObject *traj_new(so_traj *tr, PyObject *owner)
{
    TrajObject *o = PyObject_New(TrajObject, &TrajType);
    if (!o) {
        if (!owner) so_traj_delete(tr);
        return NULL;
    }
    o->tr = tr;
    o->owner = owner;
    Py_XINCREF(owner);
    return (PyObject *)o;
}

static const so_traj *traj_of(PyObject *o)
{
    if (!PyObject_TypeCheck(o, &TrajType)) {
        PyErr_SetString(PyExc_TypeError, "expected a swingopt.Motion");
        return NULL;
    }
    return ((TrajObject *)o)->tr;
}

static PyObject *py_read_motion(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwl[] = {"model", "path", "side", "map", NULL};
    PyObject *mo, *path_obj = Py_None;
    const char *side_s = "r", *map = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|Osz", kwl, &mo, &path_obj, &side_s, &map)) return NULL;
    const so_model *m = model_of(mo);
    char side;
    if (!m || side_of(side_s, &side)) return NULL;
    if (path_obj == Py_None && map)
        return PyErr_Format(InputError,
                            "map '%s' renames the columns of a data file; the built-in swing "
                            "already uses the model's names", map);
    PyObject *bytes = NULL;
    if (path_obj != Py_None && !PyUnicode_FSConverter(path_obj, &bytes)) return NULL;
    const char *path = bytes ? PyBytes_AS_STRING(bytes) : NULL;
    so_map_opts opts = {.side = side, .map = map, .differentiate = 0};
    so_error err = {0};
    so_traj *s = NULL;
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = path ? so_swing_read(m, path, &opts, &s, &err) : so_swing_default(m, &s, &err);
    Py_END_ALLOW_THREADS Py_XDECREF(bytes);
    if (rc) return raise_error(&err);
    return traj_new(s, NULL);
}

/* A C-contiguous double copy of o with the given shape (cols 0: 1-D). */
static PyArrayObject *as_array(PyObject *o, const char *what, npy_intp rows, int cols)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(o, NPY_DOUBLE, cols ? 2 : 1, cols ? 2 : 1,
                                                        NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED);
    if (!a) return NULL;
    if ((rows >= 0 && PyArray_DIM(a, 0) != rows) || (cols && PyArray_DIM(a, 1) != cols)) {
        if (cols) PyErr_Format(InputError, "%s: shape must be (%zd, %d)", what, (Py_ssize_t)rows, cols);
        else PyErr_Format(InputError, "%s: must have one value per time", what);
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

static PyObject *py_traj_from_arrays(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwl[] = {"model", "time", "q", "u", "udot", "tau", "source", NULL};
    PyObject *mo, *ot, *oq, *ou, *oa, *otau = Py_None;
    const char *source = "python";
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOOOO|Os", kwl, &mo, &ot, &oq, &ou, &oa, &otau, &source))
        return NULL;
    const so_model *m = model_of(mo);
    if (!m) return NULL;
    PyArrayObject *a[5] = {NULL};
    a[0] = as_array(ot, "time", -1, 0);
    npy_intp n = a[0] ? PyArray_DIM(a[0], 0) : 0;
    if (a[0]) a[1] = as_array(oq, "q", n, m->ndof);
    if (a[1]) a[2] = as_array(ou, "u", n, m->ndof);
    if (a[2]) a[3] = as_array(oa, "udot", n, m->ndof);
    if (a[3] && otau != Py_None) a[4] = as_array(otau, "tau", n, m->ndof);
    PyObject *res = NULL;
    if (a[3] && (otau == Py_None || a[4])) {
        so_traj *tr = calloc(1, sizeof *tr);
        if (!tr) {
            PyErr_NoMemory();
        } else if (n < 2) {
            free(tr);
            PyErr_SetString(InputError, "time: at least 2 samples");
        } else if (so_traj_alloc(tr, (int)n, m->ndof, a[4] != NULL)) {
            free(tr);
            PyErr_NoMemory();
        } else {
            size_t sz = (size_t)n * (size_t)m->ndof * sizeof(double);
            memcpy(tr->t, PyArray_DATA(a[0]), (size_t)n * sizeof(double));
            memcpy(tr->q, PyArray_DATA(a[1]), sz);
            memcpy(tr->u, PyArray_DATA(a[2]), sz);
            memcpy(tr->udot, PyArray_DATA(a[3]), sz);
            if (a[4]) memcpy(tr->tau, PyArray_DATA(a[4]), sz);
            so_traj_label(tr, m);
            snprintf(tr->source, sizeof tr->source, "%s", source);
            int ok = 1;
            for (npy_intp i = 1; i < n && ok; i++) ok = tr->t[i] > tr->t[i - 1];
            if (!ok) {
                so_traj_delete(tr);
                PyErr_SetString(InputError, "time: must increase from sample to sample");
            } else {
                res = traj_new(tr, NULL);
            }
        }
    }
    for (int i = 0; i < 5; i++) Py_XDECREF(a[i]);
    return res;
}

static int format_of(const char *format, const char *side_s, so_write_opts *w)
{
    memset(w, 0, sizeof *w);
    if (side_of(side_s, &w->side)) return -1;
    if (!format) w->format = SO_FMT_AUTO;
    else if (!strcmp(format, "simm")) w->format = SO_FMT_SIMM;
    else if (!strcmp(format, "opensim")) w->format = SO_FMT_OPENSIM;
    else {
        PyErr_Format(InputError, "format: '%s' is not simm or opensim", format);
        return -1;
    }
    return 0;
}

static PyObject *write_motion(so_motion *mo, const char *path, const so_write_opts *w, so_error *err)
{
    int rc = SO_ENUMERIC;
    Py_BEGIN_ALLOW_THREADS if (mo) rc = so_motion_write(path, mo, w, err);
    so_motion_free(mo);
    Py_END_ALLOW_THREADS if (rc) return raise_error(err);
    Py_RETURN_NONE;
}

static PyObject *py_write_traj(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwl[] = {"model", "traj", "path", "name", "format", "side", NULL};
    PyObject *mo, *to;
    const char *path, *name = NULL, *format = NULL, *side_s = "r";
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOs|zzs", kwl, &mo, &to, &path, &name, &format, &side_s))
        return NULL;
    const so_model *m = model_of(mo);
    const so_traj *tr = m ? traj_of(to) : NULL;
    so_write_opts w;
    if (!tr || format_of(format, side_s, &w)) return NULL;
    if (tr->ndof != m->ndof) return PyErr_Format(InputError, "the motion has %d coordinates, the model %d", tr->ndof, m->ndof);
    so_error err = {0};
    so_error_set(&err, SO_EENV, "out of memory");
    return write_motion(so_traj_motion(m, tr, name, SO_TRAJ_ALL), path, &w, &err);
}

/* ---- Run --------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD so_task_spec *spec;
    so_task_result *res; /* NULL until run */
    PyObject *model, *swing;
} RunObject;

static void Run_dealloc(RunObject *self)
{
    so_task_result_free(self->res); /* before the spec it points to */
    so_task_free(self->spec);
    Py_XDECREF(self->model);
    Py_XDECREF(self->swing);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *Run_summary(RunObject *self, PyObject *unused)
{
    (void)unused;
    so_summary *js = so_summary_create();
    if (!js) return PyErr_NoMemory();
    so_error err = {0};
    char *text = NULL;
    if (!so_task_summary(self->res, js, &err)) text = so_summary_print(js);
    so_summary_free(js);
    if (!text) return err.code ? raise_error(&err) : PyErr_NoMemory();
    PyObject *s = PyUnicode_FromString(text);
    free(text);
    return s;
}

static PyObject *Run_report(RunObject *self, PyObject *unused)
{
    (void)unused;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return PyErr_NoMemory();
    so_task_report(self->res, f);
    fclose(f);
    PyObject *s = PyUnicode_FromStringAndSize(buf, (Py_ssize_t)len);
    free(buf);
    return s;
}

static PyObject *Run_traj(RunObject *self, PyObject *unused)
{
    (void)unused;
    const so_traj *tr = so_task_traj(self->res);
    if (!tr) Py_RETURN_NONE;
    return traj_new((so_traj *)tr, (PyObject *)self);
}

static PyObject *Run_state(RunObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(so_run_state_name(so_task_state(self->res)));
}
static PyObject *Run_note(RunObject *self, void *c)
{
    (void)c;
    return PyUnicode_FromString(so_task_note(self->res));
}
static PyObject *Run_wall(RunObject *self, void *c)
{
    (void)c;
    return PyFloat_FromDouble(so_task_wall_seconds(self->res));
}

static PyObject *Run_metrics(RunObject *self, PyObject *unused)
{
    (void)unused;
    double x[SO_RUN_MAX_METRICS];
    const char *const *names;
    int n = so_task_metrics_names(so_task_kind(self->spec), &names);
    so_task_metrics(self->res, x);
    PyObject *d = PyDict_New();
    for (int i = 0; d && i < n; i++) {
        if (put(d, names[i], PyFloat_FromDouble(x[i]))) {
            Py_DECREF(d);
            return NULL;
        }
    }
    return d;
}

static PyObject *Run_write(RunObject *self, PyObject *args, PyObject *kw)
{
    static char *kwl[] = {"path", "format", "side", NULL};
    const char *path, *format = NULL, *side_s = "r";
    if (!PyArg_ParseTupleAndKeywords(args, kw, "s|zs", kwl, &path, &format, &side_s)) return NULL;
    so_write_opts w;
    if (format_of(format, side_s, &w)) return NULL;
    so_error err = {0};
    so_motion *mo = so_task_out_motion(self->res, &err);
    if (!mo) return raise_error(&err);
    return write_motion(mo, path, &w, &err);
}

static PyObject *Run_plot(RunObject *self, PyObject *args)
{
    const char *path;
    if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
    so_error err = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = so_task_plot(self->res, path, &err);
    Py_END_ALLOW_THREADS if (rc) return raise_error(&err);
    Py_RETURN_NONE;
}

static PyGetSetDef Run_getset[] = {
    {"state", (getter)Run_state, NULL, "ok, not_converged, failed or interrupted", NULL},
    {"note", (getter)Run_note, NULL, "why the run is not ok, or ''", NULL},
    {"wall_seconds", (getter)Run_wall, NULL, "time of the run (s)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyMethodDef Run_methods[] = {
    {"summary", (PyCFunction)Run_summary, METH_NOARGS, "the JSON summary text"},
    {"report", (PyCFunction)Run_report, METH_NOARGS, "the command's text report"},
    {"traj", (PyCFunction)Run_traj, METH_NOARGS, "the trajectory (None when failed)"},
    {"metrics", (PyCFunction)Run_metrics, METH_NOARGS, "the sweep metrics {name: value}"},
    {"write", (PyCFunction)(void (*)(void))Run_write, METH_VARARGS | METH_KEYWORDS,
     "write(path, format=None, side='r'): the table the command writes to --out"},
    {"plot", (PyCFunction)Run_plot, METH_VARARGS, "plot(path): the command's figure"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject RunType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "swingopt._Run",
    .tp_basicsize = sizeof(RunObject),
    .tp_dealloc = (destructor)Run_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A task run held by the library (internal: see swingopt.Result).",
    .tp_getset = Run_getset,
    .tp_methods = Run_methods,
};

/* One run, possibly on a helper thread. */
typedef struct job {
    const so_task_spec *spec;
    so_task_result *res;
    so_error err;
    int rc;
    int done;
    atomic_int cancel;
    pthread_mutex_t mu;
    pthread_cond_t cv;
} job;

static int job_cancelled(void *user)
{
    job *j = user;
    return atomic_load(&j->cancel) || atomic_load(&cancel_all_flag);
}

/* so_task_run, then the outputs the options named (as the command does:
 * only when the run has a result). */
static void job_run(job *j)
{
    j->rc = so_task_run(j->spec, &j->res, &j->err);
    const so_task_spec *t = j->spec;
    int outputs = so_task_output(t, "out") || so_task_output(t, "plot") || so_task_output(t, "summary") ||
                  (j->res && so_task_written(j->res, 0));
    if (j->res && outputs && so_task_state(j->res) != SO_RUN_FAILED) {
        so_error werr = {0};
        int wrc = so_task_write(j->res, &werr);
        if (wrc) {
            j->rc = wrc;
            j->err = werr;
        }
    }
}

static void *job_main(void *p)
{
    job *j = p;
    job_run(j);
    pthread_mutex_lock(&j->mu);
    j->done = 1;
    pthread_cond_signal(&j->cv);
    pthread_mutex_unlock(&j->mu);
    return NULL;
}

/* Run j with the GIL released.  From the main thread: on a helper thread,
 * checking Python's signals every 20 ms; *exc: the exception a signal
 * handler raised (new reference), or NULL. */
static int job_execute(job *j, int interruptible, PyObject **exc)
{
    *exc = NULL;
    pthread_t th;
    int threaded = interruptible && PyThread_get_thread_ident() == main_thread_id;
    pthread_mutex_init(&j->mu, NULL);
    pthread_cond_init(&j->cv, NULL);
    Py_BEGIN_ALLOW_THREADS if (threaded && pthread_create(&th, NULL, job_main, j)) threaded = 0;
    if (!threaded) {
        job_run(j);
    } else {
        for (;;) {
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            ts.tv_nsec += 20000000L;
            if (ts.tv_nsec >= 1000000000L) {
                ts.tv_sec++;
                ts.tv_nsec -= 1000000000L;
            }
            pthread_mutex_lock(&j->mu);
            while (!j->done && pthread_cond_timedwait(&j->cv, &j->mu, &ts) != ETIMEDOUT) {}
            int done = j->done;
            pthread_mutex_unlock(&j->mu);
            if (done) break;
            if (!*exc) {
                Py_BLOCK_THREADS if (PyErr_CheckSignals() < 0)
                {
                    PyObject *type, *value, *tb;
                    PyErr_Fetch(&type, &value, &tb);
                    PyErr_NormalizeException(&type, &value, &tb);
                    if (tb) PyException_SetTraceback(value, tb);
                    Py_XDECREF(type);
                    Py_XDECREF(tb);
                    *exc = value ? value : Py_NewRef(PyExc_KeyboardInterrupt);
                    atomic_store(&j->cancel, 1);
                }
                Py_UNBLOCK_THREADS
            }
        }
        pthread_join(th, NULL);
    }
    Py_END_ALLOW_THREADS pthread_mutex_destroy(&j->mu);
    pthread_cond_destroy(&j->cv);
    return j->rc;
}

/* run(task, model, swing, options, side, map) -> (Run or None, status,
 * message, exception or None).  options: [(key, text), ...] in any order;
 * they are applied in the order of the task's table, as the command line
 * applies its flags. */
static PyObject *py_run(PyObject *mod, PyObject *args, PyObject *kw)
{
    (void)mod;
    static char *kwl[] = {"task", "model", "swing", "options", "side", "map", NULL};
    const char *task_s, *side_s = "r", *map = NULL;
    PyObject *mo, *so, *opts;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "sOOO|sz", kwl, &task_s, &mo, &so, &opts, &side_s, &map))
        return NULL;
    so_task task;
    if (so_task_from_name(task_s, &task)) return PyErr_Format(PyExc_ValueError, "unknown task '%s'", task_s);
    const so_model *m = model_of(mo);
    if (!m) return NULL;
    const so_traj *s = NULL;
    if (so != Py_None && !(s = traj_of(so))) return NULL;
    char side;
    if (side_of(side_s, &side)) return NULL;
    if (!PyList_Check(opts)) return PyErr_Format(PyExc_TypeError, "options: a list of (key, value)");
    if (s && s->ndof != m->ndof)
        return PyErr_Format(InputError, "the motion has %d coordinates, the model %d", s->ndof, m->ndof);

    so_error err = {0};
    const char *fail = NULL;
    char msg[sizeof err.msg + 8];
    so_task_spec *t = so_task_create(task, m, s, &err);
    if (!t) return Py_BuildValue("(OisO)", Py_None, err.code, err.msg, Py_None);
    RunObject *run = PyObject_New(RunObject, &RunType);
    if (!run) {
        so_task_free(t);
        return NULL;
    }
    run->spec = t;
    run->res = NULL;
    run->model = Py_NewRef(mo);
    run->swing = Py_NewRef(so);
    so_task_set_side(t, side);
    so_task_set_out_optional(t, 1);
    if (!so_task_reads_swing(task) && so_task_set_map(t, map, &err)) {
        snprintf(msg, sizeof msg, "--%s", err.msg);
        fail = msg;
    }
    const so_task_option *to;
    int nt = so_task_options(task, &to);
    Py_ssize_t ng = PyList_GET_SIZE(opts);
    for (int i = 0; !fail && i < nt; i++)
        for (Py_ssize_t k = 0; !fail && k < ng; k++) {
            const char *key, *value;
            if (!PyArg_ParseTuple(PyList_GET_ITEM(opts, k), "ss", &key, &value)) {
                Py_DECREF(run);
                return NULL;
            }
            if (strcmp(key, to[i].key)) continue;
            if (so_task_set(t, key, value, NULL, 0, &err)) {
                snprintf(msg, sizeof msg, "--%s", err.msg);
                fail = msg;
            }
        }
    for (Py_ssize_t k = 0; !fail && k < ng; k++) {
        const char *key, *value;
        if (!PyArg_ParseTuple(PyList_GET_ITEM(opts, k), "ss", &key, &value)) {
            Py_DECREF(run);
            return NULL;
        }
        if (!so_task_option_find(task, key)) {
            snprintf(msg, sizeof msg, "%s: unknown option '%s'", task_s, key);
            fail = msg;
        }
    }
    if (!fail && so_task_check(t, NULL, &err)) fail = err.msg;
    if (fail) {
        PyObject *r = Py_BuildValue("(OisO)", Py_None, SO_EINPUT, fail, Py_None);
        Py_DECREF(run);
        return r;
    }
    job *j = calloc(1, sizeof *j);
    if (!j) {
        Py_DECREF(run);
        return PyErr_NoMemory();
    }
    j->spec = t;
    so_task_set_cancel(t, job_cancelled, j);
    PyObject *exc = NULL;
    int rc = job_execute(j, task != SO_TASK_INVERSE && task != SO_TASK_PREPARE, &exc);
    so_task_set_cancel(t, NULL, NULL);
    run->res = j->res;
    PyObject *r;
    if (!run->res) {
        r = Py_BuildValue("(OisO)", Py_None, rc, j->err.msg, exc ? exc : Py_None);
        Py_DECREF(run);
    } else {
        r = Py_BuildValue("(NisO)", (PyObject *)run, rc, rc ? j->err.msg : "", exc ? exc : Py_None);
    }
    Py_XDECREF(exc);
    free(j);
    return r;
}

/* ---- the option tables ------------------------------------------------------- */

static PyObject *py_options(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *task_s;
    if (!PyArg_ParseTuple(args, "s", &task_s)) return NULL;
    so_task task;
    if (so_task_from_name(task_s, &task)) return PyErr_Format(PyExc_ValueError, "unknown task '%s'", task_s);
    const so_task_option *o;
    int n = so_task_options(task, &o);
    PyObject *l = PyList_New(n);
    for (int i = 0; l && i < n; i++) {
        PyObject *row = Py_BuildValue("(szizss)", o[i].key, o[i].arg, o[i].where, o[i].def, o[i].group, o[i].help);
        if (!row) {
            Py_DECREF(l);
            return NULL;
        }
        PyList_SET_ITEM(l, i, row);
    }
    return l;
}

static PyObject *py_task_info(PyObject *mod, PyObject *args)
{
    (void)mod;
    const char *task_s;
    if (!PyArg_ParseTuple(args, "s", &task_s)) return NULL;
    so_task task;
    if (so_task_from_name(task_s, &task)) return PyErr_Format(PyExc_ValueError, "unknown task '%s'", task_s);
    const char *const *names;
    int n = so_task_metrics_names(task, &names);
    PyObject *metrics = PyTuple_New(n);
    for (int i = 0; metrics && i < n; i++) PyTuple_SET_ITEM(metrics, i, PyUnicode_FromString(names[i]));
    if (!metrics) return NULL;
    return Py_BuildValue("{s:s,s:s,s:s,s:N,s:O}", "usage", so_task_usage(task), "description",
                         so_task_description(task), "epilogue", so_task_epilogue(task), "metrics", metrics,
                         "reads_swing", so_task_reads_swing(task) ? Py_True : Py_False);
}

static PyObject *py_cancel_all(PyObject *mod, PyObject *args)
{
    (void)mod;
    int on = 1;
    if (!PyArg_ParseTuple(args, "|p", &on)) return NULL;
    atomic_store(&cancel_all_flag, on);
    Py_RETURN_NONE;
}

static PyMethodDef module_methods[] = {
    {"load_model", (PyCFunction)(void (*)(void))py_load_model, METH_VARARGS | METH_KEYWORDS,
     "load_model(path=None, side='r'): so_model_load / so_model_default"},
    {"read_motion", (PyCFunction)(void (*)(void))py_read_motion, METH_VARARGS | METH_KEYWORDS,
     "read_motion(model, path=None, side='r', map=None): so_swing_read / so_swing_default"},
    {"traj_from_arrays", (PyCFunction)(void (*)(void))py_traj_from_arrays, METH_VARARGS | METH_KEYWORDS,
     "traj_from_arrays(model, time, q, u, udot, tau=None, source='python')"},
    {"write_traj", (PyCFunction)(void (*)(void))py_write_traj, METH_VARARGS | METH_KEYWORDS,
     "write_traj(model, traj, path, name=None, format=None, side='r'): so_traj_motion + so_motion_write"},
    {"run", (PyCFunction)(void (*)(void))py_run, METH_VARARGS | METH_KEYWORDS,
     "run(task, model, swing, options, side='r', map=None) -> (run, status, message, exception)"},
    {"options", py_options, METH_VARARGS, "options(task): the task's option table"},
    {"task_info", py_task_info, METH_VARARGS, "task_info(task): usage, description, epilogue, metrics"},
    {"cancel_all", py_cancel_all, METH_VARARGS,
     "cancel_all(on=True): every running task stops at its next check while set"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "_swingopt",
                                        "The swingopt library's task layer (use the swingopt package).", -1,
                                        module_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__swingopt(void)
{
    import_array();
    if (PyType_Ready(&ModelType) < 0 || PyType_Ready(&TrajType) < 0 || PyType_Ready(&RunType) < 0) return NULL;
    PyObject *mod = PyModule_Create(&module_def);
    if (!mod) return NULL;
    main_thread_id = PyThread_get_thread_ident();
    SwingoptError = PyErr_NewExceptionWithDoc("swingopt.Error", "Base class of swingopt's errors.", NULL, NULL);
    PyObject *ib = Py_BuildValue("(OO)", SwingoptError, PyExc_ValueError);
    PyObject *nb = Py_BuildValue("(OO)", SwingoptError, PyExc_RuntimeError);
    InputError = ib ? PyErr_NewExceptionWithDoc(
                          "swingopt.InputError",
                          "Bad input: the command line's exit-2 message (file:line and the problem).", ib, NULL)
                    : NULL;
    NumericalError = nb ? PyErr_NewExceptionWithDoc(
                              "swingopt.NumericalError",
                              "Numerical failure or no convergence (the command line's exit status 1); "
                              ".result is the best point when the command writes one, .summary its summary.",
                              nb, NULL)
                        : NULL;
    Py_XDECREF(ib);
    Py_XDECREF(nb);
    if (!SwingoptError || !InputError || !NumericalError ||
        PyModule_AddObjectRef(mod, "Error", SwingoptError) || PyModule_AddObjectRef(mod, "InputError", InputError) ||
        PyModule_AddObjectRef(mod, "NumericalError", NumericalError) ||
        PyModule_AddObjectRef(mod, "Model", (PyObject *)&ModelType) ||
        PyModule_AddStringConstant(mod, "version", SO_VERSION)) {
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
