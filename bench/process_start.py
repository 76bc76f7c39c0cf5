#!/usr/bin/env python3
"""Wall and CPU time of whole swingopt processes, two builds interleaved.

usage: process_start.py BEFORE_EXE AFTER_EXE [RUNS]

Cases: `--version` (start-up alone), `passive --plot none`, `passive` (the
default PNG), each run RUNS times (21) after one warm-up, all interleaved;
CPU time is user + system from wait4.  Prints medians and minima.
"""
import os
import statistics
import sys
import tempfile
import time

exes = {'before': sys.argv[1], 'after': sys.argv[2]}
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 21
tmp = tempfile.mkdtemp()
cases = {'version': ['--version'],
         'noplot': ['passive', '--quiet', '--plot', 'none', '--out', tmp + '/b.mot', '--summary', tmp + '/b.json'],
         'plot': ['passive', '--quiet', '--out', tmp + '/a.mot', '--summary', tmp + '/a.json']}
res = {}
devnull = os.open(os.devnull, os.O_WRONLY)
for r in range(runs + 1):
    for e, exe in exes.items():
        for c, args in cases.items():
            t0 = time.monotonic()
            pid = os.fork()
            if pid == 0:
                os.dup2(devnull, 1)
                os.execv(exe, [exe] + args)
            _, st, ru = os.wait4(pid, 0)
            w = time.monotonic() - t0
            if st != 0:
                sys.exit('%s %s failed' % (e, c))
            if r:
                res.setdefault((e, c), []).append((w * 1e3, (ru.ru_utime + ru.ru_stime) * 1e3))
print(os.popen('uptime').read().strip())
for (e, c), v in sorted(res.items()):
    ws = [x[0] for x in v]
    cs = [x[1] for x in v]
    print('%-7s %-8s wall median %7.1f ms (min %6.1f)  CPU median %7.1f ms (min %6.1f)  n=%d'
          % (e, c, statistics.median(ws), min(ws), statistics.median(cs), min(cs), len(v)))
