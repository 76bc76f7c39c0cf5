#!/usr/bin/env python3
"""Whole swingopt processes compared in one run, alternated run by run.

usage: process_ab.py RUNS 'LABEL=EXE ARGS...' ['LABEL=EXE ARGS...' ...]

Each round runs every case once, in the order given, so that a change of
the machine's speed (this project's VM moves by 1.5-3x within an hour)
hits all cases alike; prints per case the median and minimum wall time
and the median CPU time (all threads, from the child's rusage) over RUNS
rounds, after one warm-up round.  The commands run in a new temporary
folder (their default outputs land there) and must exit 0.  Example, the
session's start against the working tree, with and without the figure:

  bench/process_ab.py 21 'old=/tmp/swingopt-old passive --quiet' \\
      'new=build-bench/src/cli/swingopt passive --quiet' \\
      'new none=build-bench/src/cli/swingopt passive --quiet --plot none'
"""
import os
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    runs = int(sys.argv[1])
    cases = []
    for a in sys.argv[2:]:
        label, sep, cmd = a.partition('=')
        if not sep or not cmd.strip():
            sys.exit('process_ab.py: %r is not LABEL=COMMAND' % a)
        argv = shlex.split(cmd)
        argv[0] = os.path.abspath(argv[0]) if os.path.exists(argv[0]) else argv[0]
        cases.append((label, argv))
    work = tempfile.mkdtemp(prefix='process-ab-')
    res = {label: ([], []) for label, _ in cases}
    print(os.popen('uptime').read().strip())
    for r in range(runs + 1):
        for label, argv in cases:
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.monotonic()
            p = subprocess.run(argv, cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            t1 = time.monotonic()
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            if p.returncode != 0:
                sys.exit('process_ab.py: %s: exit %d: %s' % (label, p.returncode, p.stderr.decode(errors='replace')))
            if r:
                res[label][0].append((t1 - t0) * 1e3)
                res[label][1].append((r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime) * 1e3)
    print('%d rounds, ms: wall median (min), CPU median' % runs)
    for label, _ in cases:
        w, c = res[label]
        print('  %-30s %7.1f (%5.1f)  CPU %7.1f' % (label, statistics.median(w), min(w), statistics.median(c)))
    print(os.popen('uptime').read().strip())
    subprocess.run(['rm', '-rf', work])


main()
