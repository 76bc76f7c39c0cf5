#!/usr/bin/env python3
"""Every right swing of the shipped trial (data/opensim-gait10dof), a passive
search for each, a table and a figure -- swingopt from Python.

    python3 examples/strides.py [--jobs N] [--figure results/strides.png]

The swings are the ones `swingopt prepare --swing K` cuts (toe-off to heel
strike in the right foot's vertical ground reaction force); each passive
search is `swingopt passive` on the OpenSim model's right leg.  The searches
run in a thread pool (the library releases the GIL).  The figure needs
matplotlib (python3-matplotlib); without it the table is printed alone.
"""
import argparse
import concurrent.futures
import math
import os
import sys

import swingopt

HERE = os.path.dirname(os.path.abspath(__file__))
TRIAL = os.path.join(HERE, "..", "data", "opensim-gait10dof")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trial", default=TRIAL, help="folder with subject01.osim, _IK.mot, _grf.mot")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="searches at once")
    ap.add_argument("--figure", default=os.path.join("results", "strides.png"),
                    help="figure file ('none': no figure)")
    a = ap.parse_args()

    model = swingopt.load_model(os.path.join(a.trial, "subject01.osim"), side="r")
    kin = os.path.join(a.trial, "subject01_walk_IK.mot")
    grf = os.path.join(a.trial, "subject01_walk_grf.mot")
    first = swingopt.prepare(kin, grf, model=model, swing=1)
    n = len(first.summary["swings_found"])
    swings = [first] + [swingopt.prepare(kin, grf, model=model, swing=k) for k in range(2, n + 1)]

    def search(motion):
        # one thread per search: the pool runs the searches side by side
        return swingopt.passive(model, motion, threads=1)

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(search, swings))

    hip = model.coordinates.index(model.roles["hip_angle"])
    knee = model.coordinates.index(model.roles["knee_angle"])
    hip_name, knee_name = model.coordinates[hip], model.coordinates[knee]
    print("%-6s %9s %9s %10s %11s %11s %8s %8s %10s" % (
        "swing", "toe-off s", "swing s", "status", "hip0 deg/s", "knee0 deg/s", "hip err", "knee err",
        "objective"))
    for k, (m, r) in enumerate(zip(swings, results), 1):
        s = r.summary
        v = s["initial_velocity_deg_s"]
        e = s["rms_error_deg"]
        print("%-6d %9.4f %9.4f %10s %11.1f %11.1f %8.2f %8.2f %10.3f" % (
            k, m.summary["events"][0], m.summary["duration_s"], s["status"], v[hip_name],
            v[knee_name], e["hip_angle"], e["knee_angle"], s["objective"]))

    if a.figure == "none":
        return 0
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("strides: no figure (matplotlib is not installed: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 0
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    deg = 180.0 / math.pi
    for k, (m, r) in enumerate(zip(swings, results), 1):
        pct = 100 * (m.time - m.time[0]) / (m.time[-1] - m.time[0])
        pr = 100 * (r.time - r.time[0]) / (r.time[-1] - r.time[0])
        for ax, j, name in ((axes[0], hip, "hip flexion"), (axes[1], knee, "knee angle")):
            line, = ax.plot(pct, m.q[:, j] * deg, label="swing %d data" % k)
            ax.plot(pr, r.q[:, j] * deg, "--", color=line.get_color(), label="swing %d passive" % k)
            ax.set_title(name)
            ax.set_xlabel("% of swing")
    axes[0].set_ylabel("deg")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.figure) or ".", exist_ok=True)
    fig.savefig(a.figure, dpi=120)
    print("wrote %s" % a.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
