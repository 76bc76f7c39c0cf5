"""swingopt from Python against the command line (issue 16): the same numbers
to the last printed digit, the same summaries key for key, the same error
messages; threads against one thread; reference counts and memory over
10,000 calls."""
import concurrent.futures
import gc
import json
import math
import os
import signal
import sys
import threading
import tracemalloc

import numpy as np
import pytest

import swingopt
from conftest import TRIAL, cli

DEG = 180.0 / math.pi  # the factor the library's writer uses (so_traj_motion)
TIMING = {"wall_seconds"}


def read_table(path):
    """Labels and rows of a SIMM .mot file, the numbers as printed."""
    with open(path) as f:
        lines = f.read().splitlines()
    k = lines.index("endheader")
    labels = lines[k + 1].split("\t")
    rows = [ln.split("\t") for ln in lines[k + 2:] if ln.strip()]
    return labels, rows


def printed(x, angle):
    return "%.10g" % (x * DEG if angle else x)


def assert_same_digits(motion, model, path, columns=("", "_vel", "_acc", "_torque")):
    """Every number of the command's file equals the Python array's value
    printed the way the command prints it (%.10g, angles in degrees)."""
    labels, rows = read_table(path)
    arrays = {"": motion.q, "_vel": motion.u, "_acc": motion.udot, "_torque": motion.tau}
    assert len(rows) == len(motion.time)
    got = [printed(t, False) for t in motion.time]
    assert got == [r[0] for r in rows]
    checked = 0
    for suffix in columns:
        for j, name in enumerate(model.coordinates):
            label = name + suffix
            if label not in labels:
                continue
            c = labels.index(label)
            angle = suffix != "_torque" and model.kinds[j] == "rotation"
            col = [printed(x, angle) for x in arrays[suffix][:, j]]
            assert col == [r[c] for r in rows], label
            checked += 1
    assert checked >= 3 * model.ndof


def cli_summary(tmp_path, task, *args):
    out, js = tmp_path / ("%s.mot" % task), tmp_path / ("%s.json" % task)
    rc, _, err = cli(task, "--quiet", "--out", out, "--plot", "none", "--summary", js, *args)
    assert rc == 0, err
    with open(js) as f:
        return json.load(f), out


def without_files(js):
    """The summary without the keys that name the command's output files
    (out; prepare's mot and dat): a call that writes no file has none."""
    return {k: v for k, v in js.items() if k not in ("out", "mot", "dat")}


def same_summary(a, b):
    """Equal key for key, in the same order, but for timings."""
    if isinstance(a, dict):
        assert list(a) == list(b)
        for k in a:
            if k not in TIMING:
                same_summary(a[k], b[k])
    else:
        assert a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))


# ---- the model and the motion ----------------------------------------------------------


def test_model_properties(leg):
    assert leg.coordinates == ("pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle",
                               "knee_angle", "ankle_angle")
    assert leg.kinds == ("translation",) * 2 + ("rotation",) * 4
    assert leg.total_mass == pytest.approx(sum(leg.masses.values()), rel=1e-15)
    assert leg.roles["knee_angle"] == "knee_angle"
    assert leg.gravity[1] < -9.7
    with pytest.raises(AttributeError):
        leg.ndof = 3


def test_model_osim_roles():
    m = swingopt.load_model(os.path.join(TRIAL, "subject01.osim"), side="l")
    assert m.roles["hip_angle"] == "hip_flexion_l"
    assert m.ndof == 6


def test_motion_arrays_readonly_si(swing, leg):
    assert swing.q.shape == (101, leg.ndof) and swing.time.shape == (101,)
    assert not swing.q.flags.writeable
    # the built-in swing's first hip angle as printed in data/gait_swing.mot (degrees)
    rc_labels, rows = read_table(os.path.join(os.environ.get("SWINGOPT_SOURCE_ROOT", "."),
                                              "data", "gait_swing.mot"))
    c = rc_labels.index("hip_angle")
    assert swing.q[0, 3] * DEG == pytest.approx(float(rows[0][c]), abs=5e-9)


def test_motion_round_trip(tmp_path, leg, swing):
    path = tmp_path / "rt.mot"
    swing.write(path)
    back = swingopt.read_motion(leg, path)
    # written with 10 significant digits
    np.testing.assert_allclose(back.q, swing.q, rtol=1e-9, atol=1e-12)
    d = swing.to_dict()
    assert list(d)[:2] == ["time", "pelvis_tx"] and "knee_angle_acc" in d
    made = swingopt.Motion(leg, swing.time, swing.q, swing.u, swing.udot)
    np.testing.assert_array_equal(swingopt.inverse(leg, made).tau, swingopt.inverse(leg, swing).tau)


# ---- results equal to the command line's --------------------------------------------


def test_inverse_digits_and_file(tmp_path, leg, swing):
    js, out = cli_summary(tmp_path, "inverse")
    r = swingopt.inverse(leg, swing)
    assert_same_digits(r, leg, out)
    same_summary(without_files(js), r.summary)
    mine = tmp_path / "mine.mot"
    r.write(mine)
    assert open(mine).read().split("\n", 1)[1] == open(out).read().split("\n", 1)[1]


@pytest.mark.parametrize("task,args", [
    ("forward", {}), ("forward", {"passive": "hip_angle,knee_angle", "rtol": 1e-7}),
    ("passive", {}), ("passive", {"free": ["hip", "knee", "ankle"], "ligament": "knee"}),
    ("track", {}), ("collocate", {}),
])
def test_task_equals_cli(tmp_path, leg, swing, task, args):
    flags = []
    for k, v in args.items():
        flags += ["--" + k.replace("_", "-"), ",".join(v) if isinstance(v, list) else str(v)]
    js, out = cli_summary(tmp_path, task, *flags)
    r = getattr(swingopt, task)(leg, swing, **args)
    assert r.state == "ok"
    same_summary(without_files(js), r.summary)
    assert_same_digits(r, leg, out)


def test_outputs_as_the_command(tmp_path, leg, swing):
    """out= and summary= write what the command writes."""
    js, out = cli_summary(tmp_path, "track")
    r = swingopt.track(leg, swing, out=tmp_path / "py.mot", summary=tmp_path / "py.json")
    same_summary(js, json.load(open(tmp_path / "py.json")))
    assert open(tmp_path / "py.mot").read() == open(out).read()


def trial_files():
    return os.path.join(TRIAL, "subject01_walk_IK.mot"), os.path.join(TRIAL, "subject01_walk_grf.mot")


@pytest.mark.parametrize("k", [1, 2])
def test_prepare_trial_equals_cli(tmp_path, k):
    kin, grf = trial_files()
    out, js = tmp_path / "p.mot", tmp_path / "p.json"
    rc, _, err = cli("prepare", "--quiet", "--kinematics", kin, "--grf", grf, "--swing", k,
                     "--out", out, "--summary", js)
    assert rc == 0, err
    leg = swingopt.load_model()
    m = swingopt.prepare(kin, grf, swing=k)
    assert_same_digits(m, leg, out)
    same_summary(without_files(json.load(open(js))), m.summary)
    m2 = swingopt.prepare(kin, grf, swing=k, out=tmp_path / "q.mot", summary=tmp_path / "q.json")
    assert open(tmp_path / "q.mot").read().split("\n", 1)[1] == open(out).read().split("\n", 1)[1]
    np.testing.assert_array_equal(m2.q, m.q)


def test_passive_trial_osim_equals_cli(tmp_path):
    kin, grf = trial_files()
    osim = os.path.join(TRIAL, "subject01.osim")
    rc, _, err = cli("prepare", "--quiet", "--kinematics", kin, "--grf", grf, "--out", tmp_path / "s.mot",
                     "--model", osim)
    assert rc == 0, err
    js, out = cli_summary(tmp_path, "passive", "--model", osim, "--data", tmp_path / "s.mot")
    model = swingopt.load_model(osim)
    r = swingopt.passive(model, swingopt.read_motion(model, tmp_path / "s.mot"))
    same_summary(without_files(js), r.summary)
    assert_same_digits(r, model, out)


# ---- errors --------------------------------------------------------------------------


def cli_message(task, *args):
    rc, _, err = cli(task, "--quiet", "--plot", "none", *args)
    prefix = "swingopt %s: " % task
    first = err.splitlines()[0]
    assert first.startswith(prefix)
    return rc, first[len(prefix):]


def test_bad_file_message(tmp_path, leg):
    bad = tmp_path / "bad.mot"
    bad.write_text("name x\nendheader\ntime hip_angle\n0 1\n0.1 zz\n")
    rc, msg = cli_message("inverse", "--data", bad)
    assert rc == 2
    with pytest.raises(swingopt.InputError) as e:
        swingopt.read_motion(leg, bad)
    assert str(e.value) == msg and str(bad) in msg


def test_bad_model_message(tmp_path):
    bad = tmp_path / "bad.sd"
    bad.write_text("gravity = 0 -9.81\n")
    rc, msg = cli_message("inverse", "--model", bad)
    assert rc == 2
    with pytest.raises(swingopt.InputError) as e:
        swingopt.load_model(bad)
    assert str(e.value) == msg


@pytest.mark.parametrize("task,kw,flag", [
    ("passive", {"rtol": "abc"}, ["--rtol", "abc"]),
    ("passive", {"maxeval": 1}, ["--maxeval", "1"]),
    ("forward", {"passive": "elbow"}, ["--passive", "elbow"]),
    ("collocate", {"nodes": 0}, ["--nodes", "0"]),
])
def test_bad_option_message(leg, swing, task, kw, flag):
    rc, msg = cli_message(task, *flag)
    assert rc == 2
    with pytest.raises(swingopt.InputError) as e:
        getattr(swingopt, task)(leg, swing, **kw)
    assert str(e.value) == msg


def test_unknown_option(leg, swing):
    with pytest.raises(swingopt.InputError, match="passive: unknown option 'no-such'"):
        swingopt.passive(leg, swing, no_such=1)


def test_numerical_error_best_point(tmp_path, leg, swing):
    args = {"maxeval": 2, "global_": "none", "step_tol": 1e-9}
    rc, msg = cli_message("passive", "--maxeval", "2", "--global", "none", "--step-tol", "1e-9",
                          "--out", tmp_path / "nc.mot", "--summary", tmp_path / "nc.json")
    assert rc == 1
    with pytest.raises(swingopt.NumericalError) as e:
        swingopt.passive(leg, swing, **args)
    assert str(e.value) == msg
    assert e.value.result.state == "not_converged"
    same_summary(without_files(json.load(open(tmp_path / "nc.json"))), e.value.summary)
    assert_same_digits(e.value.result, leg, tmp_path / "nc.mot")


def test_numerical_failure_no_result(leg, swing):
    rc, msg = cli_message("forward", "--max-steps", "3", "--out", "/dev/null")
    assert rc == 1
    with pytest.raises(swingopt.NumericalError) as e:
        swingopt.forward(leg, swing, max_steps=3)
    assert str(e.value) == msg and e.value.result is None


# ---- threads, interrupts ---------------------------------------------------------------


def test_threads_same_as_one_thread(leg, swing):
    weights = [0, 0.5, 1, 2]
    one = [swingopt.passive(leg, swing, end_weight=w, threads=1) for w in weights]
    with concurrent.futures.ThreadPoolExecutor(4) as ex:
        many = list(ex.map(lambda w: swingopt.passive(leg, swing, end_weight=w, threads=1), weights))
    for a, b in zip(one, many):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.tau, b.tau)
        same_summary(a.summary, b.summary)
    assert len({r.summary["objective_deg"] if "objective_deg" in r.summary else r.q[-1, 3]
                for r in one}) > 1


def test_gil_released(leg, swing):
    """While a search runs in a worker thread, the main thread runs Python:
    with the GIL held through the call it could not tick until the end."""
    import time
    state = {"in": False}

    def work():
        state["in"] = True
        # a 15 x 15 grid: about 0.2 s even in a fast build, so the main
        # thread has time to tick (the default search can end within 50 ms)
        return swingopt.passive(leg, swing, threads=1, grid=15)
    with concurrent.futures.ThreadPoolExecutor(1) as ex:
        fut = ex.submit(work)
        ticks = 0
        while not fut.done():
            time.sleep(0.01)
            ticks += state["in"] and not fut.done()
        assert fut.result().state == "ok"
    assert ticks >= 5, ticks


def test_ctrl_c_cancels(leg, swing):
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        # 81 x 81 = 6561 grid simulations: seconds even in a fast build,
        # so the signal at 0.3 s always comes during the search
        swingopt.passive(leg, swing, grid=81)
    timer.join()
    assert e.value.result.state == "interrupted"
    assert e.value.result.summary["status"] == "interrupted"
    assert e.value.result.wall_seconds < 3


# ---- documentation ---------------------------------------------------------------------


def test_help_lists_the_table():
    doc = swingopt.passive.__doc__
    for key, arg, default, group, help_ in swingopt.options("passive"):
        assert key in doc
        if default:
            assert "(default %s)" % default in doc
    assert "max_starts=N" in doc and "(default 3)" in doc and "global_=grid|none" in doc
    for f in (swingopt.load_model, swingopt.read_motion, swingopt.prepare, swingopt.inverse,
              swingopt.Motion.write, swingopt.Result.write, swingopt.Motion.to_dict):
        assert f.__doc__ and len(f.__doc__) > 40


# ---- no leaks --------------------------------------------------------------------------


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_no_leak_10000_calls(leg, swing):
    def calls(n):
        for i in range(n):
            r = swingopt.inverse(leg, swing)
            r.tau[0, 0]
            if i % 10 == 0:
                r.summary
            try:
                swingopt.inverse(leg, swing, no_such=1)
            except swingopt.InputError:
                pass
    calls(500)
    gc.collect()
    refs = (sys.getrefcount(leg), sys.getrefcount(swing), sys.getrefcount(swing._traj))
    rss0 = rss_kb()
    tracemalloc.start()
    snap0 = tracemalloc.take_snapshot()
    calls(10000)
    gc.collect()
    snap1 = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in snap1.compare_to(snap0, "filename"))
    assert (sys.getrefcount(leg), sys.getrefcount(swing), sys.getrefcount(swing._traj)) == refs
    assert grown < 64 * 1024, grown  # Python objects: none kept per call
    # C memory: a leak of one result per call would be > 10000 * 101 * 6 * 8 B = 48 MB
    assert rss_kb() - rss0 < 4096
