#!/usr/bin/env python3
"""Where the time of one swingopt process goes: its SWINGOPT_PROFILE stages.

usage: process_profile.py EXE [RUNS] [-- ARGS...]

Runs `EXE ARGS` (default: `passive --quiet` with its default figure, an
SVG, then with `--plot FILE.png`, then with `--plot none`) RUNS times (21) after one warm-up with SWINGOPT_PROFILE=1 and
prints, per stage, the median wall and CPU time since the previous stage
(so_profile_mark, include/swingopt/common.h).  Two rows come from outside:
"exec .. main" is the CPU time the process had used when main started (the
kernel's exec and the dynamic linker; its wall time is the process's wall
time as seen by the parent less main .. exit) and "exit .. end" is what the
process used after its last mark (atexit handlers, library destructors,
unmapping), from wait4.  CPU time is all threads'.
"""
import os
import re
import statistics
import sys
import tempfile
import time

LINE = re.compile(r'swingopt profile: (.*?)\s+wall\s+([\d.]+) ms\s+cpu\s+([\d.]+) ms\s+\(\+([\d.]+), \+([\d.]+)\)')


def run(argv):
    r, w = os.pipe()
    t0 = time.monotonic()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        os.dup2(w, 2)
        os.environ['SWINGOPT_PROFILE'] = '1'
        os.execv(argv[0], argv)
    os.close(w)
    err = b''
    while True:
        b = os.read(r, 65536)
        if not b:
            break
        err += b
    os.close(r)
    _, st, ru = os.wait4(pid, 0)
    wall = (time.monotonic() - t0) * 1e3
    if st != 0:
        sys.exit('%s failed: %s' % (' '.join(argv), err.decode(errors='replace')))
    marks = [(m.group(1), float(m.group(2)), float(m.group(3)), float(m.group(4)), float(m.group(5)))
             for m in map(LINE.match, err.decode().splitlines()) if m]
    cpu = (ru.ru_utime + ru.ru_stime) * 1e3
    return wall, cpu, marks


def profile(exe, args, runs):
    rows = {}
    order = []
    totals = []
    for k in range(runs + 1):
        wall, cpu, marks = run([exe] + args)
        if not k:
            continue
        first, last = marks[0], marks[-1]
        stages = [('exec .. main', wall - (last[1] - first[1]), first[2])]
        stages += [(name, dw, dc) for name, _, _, dw, dc in marks[1:]]
        stages.append(('exit .. end', 0.0, cpu - last[2]))
        for name, dw, dc in stages:
            if name not in rows:
                rows[name] = []
                order.append(name)
            rows[name].append((dw, dc))
        totals.append((wall, cpu))
    print('swingopt %s (%d runs; medians, ms)' % (' '.join(args), runs))
    print('  %-28s %8s %8s' % ('stage', 'wall', 'CPU'))
    for name in order:
        v = rows[name]
        print('  %-28s %8.2f %8.2f' % (name, statistics.median(x[0] for x in v), statistics.median(x[1] for x in v)))
    print('  %-28s %8.2f %8.2f' % ('whole process', statistics.median(x[0] for x in totals),
                                   statistics.median(x[1] for x in totals)))


def main():
    argv = sys.argv[1:]
    extra = None
    if '--' in argv:
        i = argv.index('--')
        argv, extra = argv[:i], argv[i + 1:]
    if not argv:
        sys.exit(__doc__)
    exe = argv[0]
    runs = int(argv[1]) if len(argv) > 1 else 21
    print(os.popen('uptime').read().strip())
    tmp = tempfile.mkdtemp()
    cases = [extra] if extra else [
        ['passive', '--quiet', '--out', tmp + '/a.mot', '--summary', tmp + '/a.json'],
        ['passive', '--quiet', '--plot', tmp + '/c.png', '--out', tmp + '/c.mot', '--summary', tmp + '/c.json'],
        ['passive', '--quiet', '--plot', 'none', '--out', tmp + '/b.mot', '--summary', tmp + '/b.json']]
    for args in cases:
        profile(exe, args, runs)
    print(os.popen('uptime').read().strip())


main()
