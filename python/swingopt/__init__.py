"""swingopt: swing-phase gait simulation and optimisation (the C library's
task layer, driven from Python).

    >>> import swingopt
    >>> leg = swingopt.load_model()               # the built-in four-link leg
    >>> swing = swingopt.read_motion(leg)          # the built-in swing
    >>> r = swingopt.passive(leg, swing, free="hip,knee")
    >>> r.summary["error_rms_deg"], r.q.shape

Every task (inverse, forward, passive, track, collocate, prepare) is the
library's so_task_run with the options of the command line's
`swingopt TASK`: keyword arguments are named like the flags with '_' for
'-' (max_steps=... is --max-steps; global_= is --global), given as numbers, strings, lists
(joined by commas), dicts ({"hip_angle": 2} is hip_angle=2) or booleans
for switches, and checked by the same option tables.  Arrays are rows x
coordinates in SI units (radians, metres; tau in N m and N).

Bad input raises InputError with the command line's message; a numerical
failure or a search that did not converge raises NumericalError (its
.result holds the best point when the command would write one).  Ctrl-C
stops a running solve at its next check and raises KeyboardInterrupt with
the best point so far as .result.  The GIL is released while a task runs:
tasks in a concurrent.futures.ThreadPoolExecutor run in parallel (models
and motions are read-only and may be shared).
"""
import json as _json
import keyword as _keyword
import os as _os

from . import _swingopt as _so
from ._swingopt import Error, InputError, Model, NumericalError, cancel_all

__all__ = ["load_model", "read_motion", "prepare", "inverse", "forward", "passive", "track",
           "collocate", "Model", "Motion", "Result", "Error", "InputError", "NumericalError",
           "cancel_all", "options"]
__version__ = _so.version


def load_model(path=None, side="r"):
    """Load a model: an .sd file, an OpenSim .osim model (imported for the
    leg `side`, 'r' or 'l'), or the built-in four-link leg (path None).

    The model is read-only (coordinates, kinds, roles, bodies, masses,
    total_mass, gravity, note, source) and may be shared by any number of
    tasks and threads.  Raises InputError naming file:line on bad input."""
    return _so.load_model(None if path is None else _os.fspath(path), side)


class Motion:
    """A motion: time (rows,), q, u, udot (rows x coordinates; rad, m, rad/s,
    ...) and tau (N m, N) or None, read-only numpy arrays; names (the
    coordinates of the columns), source, model.  Made by read_motion,
    prepare, Result.motion, or from arrays:

        swingopt.Motion(model, time, q, u, udot, tau=None)

    (copied; SI units, one column per model coordinate)."""

    def __init__(self, model, time, q, u, udot, tau=None, source="python"):
        self._set(model, _so.traj_from_arrays(model, time, q, u, udot, tau, source))

    def _set(self, model, traj, summary=None):
        self.model = model
        self._traj = traj
        self.time = traj.time
        self.q, self.u, self.udot, self.tau = traj.q, traj.u, traj.udot, traj.tau
        self.names = traj.names
        self.source = traj.source
        self.summary = summary

    @classmethod
    def _wrap(cls, model, traj, summary=None):
        m = cls.__new__(cls)
        m._set(model, traj, summary)
        return m

    def __len__(self):
        return len(self.time)

    def __repr__(self):
        return "<swingopt.Motion from %s: %d rows, %.4f to %.4f s>" % (
            self.source, len(self.time), self.time[0], self.time[-1])

    def to_dict(self):
        """The columns as a dict of 1-D arrays named as in the command's motion
        files (time, <q>, <q>_vel, <q>_acc, <q>_torque), in SI units
        (radians): pandas.DataFrame(motion.to_dict()) is a table."""
        d = {"time": self.time}
        groups = [("", self.q), ("_vel", self.u), ("_acc", self.udot)]
        if self.tau is not None:
            groups.append(("_torque", self.tau))
        for suffix, a in groups:
            for j, n in enumerate(self.names):
                d[n + suffix] = a[:, j]
        return d

    def write(self, path, format=None, side="r"):
        """Write a motion file as the commands do (angles in degrees): SIMM
        .mot, or OpenSim storage for .sto or format='opensim' with OpenSim's
        column names for `side`."""
        stem = _os.path.splitext(_os.path.basename(_os.fspath(path)))[0]
        _so.write_traj(self.model, self._traj, _os.fspath(path), stem, format, side)


def read_motion(model, path=None, side="r", map=None):
    """Read a swing (q, u, udot for every coordinate of model) from a .mot,
    .sto or .dat file, as --data FILE does (OpenSim column names for `side`;
    map: column overrides "q=COL,..." as --map), or the built-in swing
    (path None).  Returns a Motion; raises InputError naming file:line."""
    if isinstance(map, dict):
        map = ",".join("%s=%s" % kv for kv in map.items())
    return Motion._wrap(model, _so.read_motion(model, None if path is None else _os.fspath(path), side, map))


class Result:
    """The result of a task: time, q, u, udot, tau (read-only numpy arrays,
    rows x coordinates, SI units; tau None where the task has no forces),
    names; summary (the dict of the command's JSON summary, key for key);
    state ('ok', 'not_converged', 'interrupted'), note, wall_seconds,
    metrics (a sweep row's numbers), report() (the command's text report),
    motion (the trajectory as a Motion, e.g. to feed another task),
    write(path) (the command's --out table), plot(path) (its figure)."""

    def __init__(self, task, model, run):
        self.task = task
        self.model = model
        self._run = run
        traj = run.traj()
        self._traj = traj
        if traj is not None:
            self.time = traj.time
            self.q, self.u, self.udot, self.tau = traj.q, traj.u, traj.udot, traj.tau
            self.names = traj.names
        else:
            self.time = self.q = self.u = self.udot = self.tau = None
            self.names = model.coordinates
        self._summary = None

    @property
    def summary(self):
        if self._summary is None:
            self._summary = _json.loads(self._run.summary())
        return self._summary

    @property
    def state(self):
        return self._run.state

    @property
    def note(self):
        return self._run.note

    @property
    def wall_seconds(self):
        return self._run.wall_seconds

    @property
    def metrics(self):
        return self._run.metrics()

    @property
    def motion(self):
        return None if self._traj is None else Motion._wrap(self.model, self._traj)

    def report(self):
        """The text report `swingopt TASK` prints on stdout."""
        return self._run.report()

    def write(self, path, format=None, side="r"):
        """Write what `swingopt TASK --out path` writes (SIMM .mot; OpenSim
        storage for .sto or format='opensim')."""
        self._run.write(_os.fspath(path), format, side)

    def plot(self, path):
        """Draw the figure of `swingopt TASK --plot path` (.png, .svg, .pdf)."""
        self._run.plot(_os.fspath(path))

    def __repr__(self):
        return "<swingopt.Result of %s: %s, %s rows>" % (
            self.task, self.state, "no" if self.time is None else len(self.time))


def _scalar(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, _os.PathLike):
        return _os.fspath(v)
    return str(v)


def _text(v):
    """An option value as the command line's text."""
    if isinstance(v, dict):
        return ",".join("%s=%s" % (k, _scalar(x)) for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return ",".join(_scalar(x) for x in v)
    return _scalar(v)


def _key(name):
    """A keyword argument's option name: '_' for '-'; a trailing '_' (global_,
    for the Python keyword) is dropped."""
    return (name[:-1] if name.endswith("_") else name).replace("_", "-")


def _pyname(key):
    name = key.replace("-", "_")
    return name + "_" if _keyword.iskeyword(name) else name


def _options(kwargs):
    return [(_key(k), _text(v)) for k, v in kwargs.items() if v is not None]


def _run(task, model, motion, kwargs, side="r", map=None):
    if not isinstance(model, Model):
        raise TypeError("%s: model must be a swingopt.Model (swingopt.load_model())" % task)
    traj = None
    if motion is not None:
        if not isinstance(motion, Motion):
            raise TypeError("%s: motion must be a swingopt.Motion (swingopt.read_motion())" % task)
        traj = motion._traj
    run, status, message, exc = _so.run(task, model, traj, _options(kwargs), side, map)
    result = Result(task, model, run) if run is not None else None
    if exc is not None:
        exc.result = result
        raise exc
    if status == 2:
        raise InputError(message)
    if status:
        err = NumericalError(message)
        err.result = result if result is not None and result.state != "failed" else None
        err.summary = None
        if result is not None:
            try:
                err.summary = result.summary
            except Error:
                pass
        raise err
    return result


def prepare(kinematics, grf=None, model=None, side="r", map=None, **options):
    """Cut one swing from a measured trial, as `swingopt prepare`: smooth the
    inverse-kinematics positions, differentiate, find toe-off and heel strike
    in the ground reaction forces grf (or give events=(T0, T1)).
    Returns a Motion (its .summary is the command's JSON summary).
    model: the model whose coordinates are prepared (None: the built-in
    leg); side: the leg ('r' or 'l'); map: column overrides."""
    model = load_model() if model is None else model
    options["kinematics"] = _os.fspath(kinematics)
    if grf is not None:
        options["grf"] = _os.fspath(grf)
    if isinstance(map, dict):
        map = ",".join("%s=%s" % kv for kv in map.items())
    r = _run("prepare", model, None, options, side, map)
    return Motion._wrap(model, r._traj, r.summary)


def _make(task):
    def fn(model, motion=None, side="r", **options):
        if motion is None:
            motion = read_motion(model)
        return _run(task, model, motion, options, side)
    fn.__name__ = fn.__qualname__ = task
    return fn


inverse = _make("inverse")
forward = _make("forward")
passive = _make("passive")
track = _make("track")
collocate = _make("collocate")


def options(task):
    """The option table of a task: [(name, argument, default, group, help)],
    name as the keyword argument (with '_')."""
    return [(_pyname(k), arg, d, g, h) for k, arg, where, d, g, h in _so.options(task)]


def _doc(task, head):
    info = _so.task_info(task)
    lines = [head, "", info["description"], ""]
    lines.append("Options (keyword arguments; `swingopt %s --NAME` with '_' for '-'; "
                 "None leaves the default):" % task)
    group = None
    for key, arg, where, default, grp, help_ in _so.options(task):
        if grp != group:
            lines += ["", "  %s:" % grp]
            group = grp
        name = _pyname(key) + ("=" + arg if arg else "=True")
        text = help_.replace("\n", " ")
        if default:
            text += " (default %s)" % default
        if not where & 1:
            text += " [problem files only]"
        lines.append("    %s" % name)
        lines.append("        %s" % text)
    if info["metrics"]:
        lines += ["", "Result.metrics: " + ", ".join(info["metrics"])]
    return "\n".join(lines)


_HEADS = {
    "inverse": "inverse(model, motion=None, side='r', **options) -> Result\n\n"
               "Inverse dynamics of the swing (swingopt inverse): tau is the generalized force\n"
               "of every coordinate at every sample.  motion None: the built-in swing.",
    "forward": "forward(model, motion=None, side='r', **options) -> Result\n\n"
               "Forward simulation (swingopt forward).  motion None: the built-in swing.",
    "passive": "passive(model, motion=None, side='r', **options) -> Result\n\n"
               "Passive swing search (swingopt passive).  motion None: the built-in swing.",
    "track": "track(model, motion=None, side='r', **options) -> Result\n\n"
             "Tracking simulation (swingopt track).  motion None: the built-in swing.",
    "collocate": "collocate(model, motion=None, side='r', **options) -> Result\n\n"
                 "Direct collocation (swingopt collocate).  motion None: the built-in swing.",
}
for _t, _f in (("inverse", inverse), ("forward", forward), ("passive", passive), ("track", track),
               ("collocate", collocate)):
    _f.__doc__ = _doc(_t, _HEADS[_t])
prepare.__doc__ = _doc("prepare", prepare.__doc__.strip())
del _t, _f
