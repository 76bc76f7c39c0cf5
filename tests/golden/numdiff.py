#!/usr/bin/env python3
"""Compare two golden output trees number by number (golden.sh with a
-Dnative=true build, where fused multiply-adds change rounding, so printed
digits differ while the results agree).

usage: numdiff.py EXPECTED_DIR ACTUAL_DIR

The same files must exist on both sides.  Text files are split into
tokens; non-numeric tokens must be equal, numbers must agree to
|a - b| <= RTOL |a| + ATOL (RTOL 5e-3, ATOL 1e-3, in the files' own
units: degrees, deg/s, N m, N, seconds).  Measured on this project's
cases: rounding changes of 1e-16 move the passive search's answer within
its own tolerance (xtol 1e-5 rad/s), and the forward simulation of the
uncontrolled swing from that answer amplifies it to 1.1e-3 relative by
the end of the swing (passive with the knee ligament); tracking errors of
~1e-4 deg change by ~1e-4 deg; inverse dynamics, collocation and prepare
agree to 1e-9.  How a solver got
there is not compared, only where it got: work counts (integrator steps,
right-hand-side evaluations, optimiser evaluations and iterations) and the
optimiser's stop test (which of two equivalent tests fired first), and
the time at which a nearly flat error curve has its maximum.  One outcome
is decided by rounding itself and is listed in ALLOW: the track-weight
sweep's last point, W = 1e10, where (as `swingopt collocate --help` says)
rounding limits whether Ipopt reaches its tolerance; its status may differ.  Image hashes (*.sha256) are not compared: a pixel can
change with a last digit.  Prints the first differences; exit 1 on any.
"""
import csv
import json
import os
import re
import sys

RTOL, ATOL = 5e-3, 1e-3
# tokens: split at white space, commas and HTML/JSON punctuation
SPLIT = re.compile(r'[\s,<>="]+|(?<=:)')
NUM = re.compile(r'^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?[,;)]?$')
# "1259 steps, 2556 right-hand-side evaluations", "evaluations": 123
WORK = re.compile(r'(steps|evaluations|right-hand-side|iterations|simulations|"evals"|"nevals"|"rhs_evals"|'
                  r'"nlopt_result"|converged: |max_error_time|quasi_newton|gauss_newton|"grid"|"local"|"polish"|"with_sensitivities")')


def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def number(tok):
    t = tok.rstrip(',;)')
    try:
        return float(t)
    except ValueError:
        return None


# (file name, line, column) whose value rounding itself decides
ALLOW = {('track_weight.csv', 23, 3), ('track_weight.csv', 23, 4)}


def same_token(p, q):
    if p == q:
        return True
    if len(p) > 200 and len(q) > 200:
        return True  # an embedded image (base64 data URI in report.html)
    u, v = number(p), number(q)
    return u is not None and v is not None and abs(u - v) <= RTOL * abs(u) + ATOL


def compare_csv(a_path, b_path, la, lb, report):
    """Sweep tables: column by column, skipping work counts and the
    solver's free-text note."""
    ok = True
    skip = set()
    for i, (x, y) in enumerate(zip(la, lb), 1):
        if x.startswith('#'):
            continue
        rx, ry = next(csv.reader([x])), next(csv.reader([y]))
        if not skip:
            skip = {k for k, name in enumerate(rx) if WORK.search(name) or name in ('note', 'iterations')}
            skip.add(-1)
            if rx != ry:
                report(f'{b_path}:{i}: header {x!r} -> {y!r}')
                return False
            continue
        if len(rx) != len(ry):
            report(f'{b_path}:{i}: {len(rx)} columns, now {len(ry)}')
            ok = False
            continue
        for k, (p, q) in enumerate(zip(rx, ry)):
            if (os.path.basename(b_path), i, k + 1) in ALLOW:
                continue
            if k not in skip and not same_token(p, q):
                report(f'{b_path}:{i}: column {k + 1}: {p} -> {q}')
                ok = False
    return ok


def compare_json(path, a, b, key, report):
    """Summaries: key by key, skipping work counts (by key name)."""
    if WORK.search('"' + key.split('.')[-1] + '"') or WORK.search(key):
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        if list(a) != list(b):
            report(f'{path}: {key or "top level"}: keys {list(a)} -> {list(b)}')
            return False
        return all([compare_json(path, a[k], b[k], f'{key}.{k}' if key else k, report) for k in a])
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return all([compare_json(path, x, y, key, report) for x, y in zip(a, b)])
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if abs(a - b) <= RTOL * abs(a) + ATOL:
            return True
    elif a == b:
        return True
    report(f'{path}: {key}: {a!r} -> {b!r}')
    return False


def load_json(text):
    try:
        return json.loads(text.replace('<T>', 'null'))
    except ValueError:
        return None


def compare(a_path, b_path, report):
    with open(a_path, errors='replace') as fa, open(b_path, errors='replace') as fb:
        ta, tb = fa.read(), fb.read()
    if a_path.endswith('.json'):
        ja, jb = load_json(ta), load_json(tb)
        if ja is not None and jb is not None:
            return compare_json(b_path, ja, jb, '', report)
    la, lb = ta.splitlines(), tb.splitlines()
    if len(la) != len(lb):
        report(f'{a_path}: {len(la)} lines, now {len(lb)}')
        return False
    if a_path.endswith('.csv'):
        return compare_csv(a_path, b_path, la, lb, report)
    ok = True
    for i, (x, y) in enumerate(zip(la, lb), 1):
        if x == y:
            continue
        if WORK.search(x) and WORK.search(y):
            continue
        tx = [t for t in SPLIT.split(x.strip()) if t]
        ty = [t for t in SPLIT.split(y.strip()) if t]
        if len(tx) != len(ty):
            report(f'{b_path}:{i}: {x[:200]!r} -> {y[:200]!r}')
            ok = False
            continue
        for p, q in zip(tx, ty):
            if not same_token(p, q):
                report(f'{b_path}:{i}: {p[:80]} -> {q[:80]}')
                ok = False
    return ok


def main():
    exp, act = sys.argv[1], sys.argv[2]
    fe, fa = files(exp), files(act)
    shown = [0]

    def report(msg):
        if shown[0] < 20:
            print(msg)
        shown[0] += 1

    ok = True
    for f in sorted(fe ^ fa):
        report(f'only in {"expected" if f in fe else "actual"}: {f}')
        ok = False
    for f in sorted(fe & fa):
        if f.endswith('.sha256'):
            continue
        ok &= compare(os.path.join(exp, f), os.path.join(act, f), report)
    if shown[0] > 20:
        print(f'... {shown[0] - 20} more')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
