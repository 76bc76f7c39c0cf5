#!/usr/bin/env python3
"""Benchmark of the Python module (issue 16; not a test).

1. Per-call overhead: swingopt.inverse(leg, swing) on the built-in swing
   against the same task-layer call in C (bench_task_call: so_task_create,
   so_task_check, so_task_run, free), median microseconds per call.
2. A 10-stride passive loop: the shipped trial's right swings (two; used five
   times each, so ten searches) on its OpenSim model, run from Python in a
   thread pool of --jobs threads (one search thread each) against
   `swingopt sweep` over the same ten stride files with --jobs (which runs
   each point with one thread, too), in the order Python, sweep, sweep,
   Python.  Both give the same numbers (checked).

usage: PYTHONPATH=build/python python3 bench/python_bench.py
           [--exe build/src/cli/swingopt] [--bench-exe build-bench/bench/bench_task_call]
           [--reps 15] [--jobs 2] [--skip-strides]
"""
import argparse
import concurrent.futures
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time

import swingopt

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
TRIAL = os.path.join(ROOT, "data", "opensim-gait10dof")


def c_loop(bench_exe):
    """One loop of the C program: microseconds per call."""
    out = subprocess.run([bench_exe, "--reps", "1"], check=True, capture_output=True, text=True).stdout
    return float(out.split("median ")[1].split(" us")[0])


def per_call(reps, bench_exe, min_s=0.03):
    """Interleaved loops (one C loop, then one of each Python case, per
    repetition) so that the shared machine's load hits all cases alike."""
    leg = swingopt.load_model()
    swing = swingopt.read_motion(leg)
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            swingopt.inverse(leg, swing)
        if time.perf_counter() - t0 >= min_s:
            break
        n *= 2
    cases = {"C task layer (bench_task_call)": [], "swingopt.inverse()": [],
             "swingopt.inverse().summary": []}
    for _ in range(reps):
        if bench_exe:
            cases["C task layer (bench_task_call)"].append(c_loop(bench_exe))
        for label, touch in (("swingopt.inverse()", False), ("swingopt.inverse().summary", True)):
            t0 = time.perf_counter()
            for _ in range(n):
                r = swingopt.inverse(leg, swing)
                if touch:
                    r.summary
            cases[label].append((time.perf_counter() - t0) / n * 1e6)
    return {k: (statistics.median(v), min(v), max(v)) for k, v in cases.items() if v}, n


def strides(exe, jobs, tmp):
    osim = os.path.join(TRIAL, "subject01.osim")
    kin = os.path.join(TRIAL, "subject01_walk_IK.mot")
    grf = os.path.join(TRIAL, "subject01_walk_grf.mot")
    model = swingopt.load_model(osim)
    files = []
    for k in (1, 2):
        path = os.path.join(tmp, "stride%d.mot" % k)
        subprocess.run([exe, "prepare", "--quiet", "--kinematics", kin, "--grf", grf, "--swing", str(k),
                        "--model", osim, "--out", path], check=True)
        files.append(path)
    ten = [files[i % 2] for i in range(10)]
    names = [os.path.basename(f) for f in ten]  # inih's 198-character lines: the sweep runs in tmp

    ini = os.path.join(tmp, "strides.ini")
    with open(ini, "w") as f:
        f.write("[sweep]\nstride = list %s\nout = %s\n[problem]\ntask = passive\nmodel = %s\n"
                "data = ${stride}\n" % (", ".join(names), "strides.csv", osim))

    def python_loop():
        t0 = time.perf_counter()
        motions = [swingopt.read_motion(model, f) for f in ten]
        with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
            res = list(pool.map(lambda m: swingopt.passive(model, m, threads=1), motions))
        return time.perf_counter() - t0, res

    def cli_sweep():
        for old in ("strides.csv", "strides.csv.part"):  # a complete CSV would be kept, not rerun
            if os.path.exists(os.path.join(tmp, old)):
                os.remove(os.path.join(tmp, old))
        t0 = time.perf_counter()
        subprocess.run([exe, "sweep", ini, "--jobs", str(jobs), "--quiet", "--no-plot"], check=True, cwd=tmp)
        return time.perf_counter() - t0

    # Python, command line, command line, Python: a drift in the machine's
    # load hits both alike; the means of two are quoted
    t_py1, results = python_loop()
    t_cli = [cli_sweep(), cli_sweep()]
    t_py2, _ = python_loop()
    t_py = [t_py1, t_py2]
    with open(os.path.join(tmp, "strides.csv")) as f:
        rows = list(csv.DictReader(ln for ln in f if not ln.startswith("#")))
    col = "objective"
    # the CSV prints 9 significant digits
    same = all(abs(float(row[col]) - r.summary["objective"]) <= 1e-8 * abs(r.summary["objective"])
               for row, r in zip(rows, results))
    return t_py, t_cli, col, same


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "src", "cli", "swingopt"))
    ap.add_argument("--bench-exe", default=os.path.join(ROOT, "build-bench", "bench", "bench_task_call"))
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--skip-strides", action="store_true")
    a = ap.parse_args()

    bench_exe = a.bench_exe if os.path.exists(a.bench_exe) else None
    if not bench_exe:
        print("(no %s: build it with bash bench/run.sh or -Dbench=true)" % a.bench_exe)
    res, n = per_call(a.reps, bench_exe)
    for label, (med, lo, hi) in res.items():
        print("%-32s median %7.2f us per call, min %7.2f, max %7.2f" % (label, med, lo, hi))
    print("(%d interleaved repetitions; Python loops of %d calls)" % (a.reps, n))
    if a.skip_strides:
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        t_py, t_cli, col, same = strides(a.exe, a.jobs, tmp)
    py, cl = statistics.mean(t_py), statistics.mean(t_cli)
    print("10 passive searches, --jobs %d: Python thread pool %s s (mean %.2f), swingopt sweep %s s "
          "(mean %.2f), ratio %.3f; %s equal: %s" % (
              a.jobs, "/".join("%.2f" % t for t in t_py), py, "/".join("%.2f" % t for t in t_cli), cl,
              py / cl, col, same))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
