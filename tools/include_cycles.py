#!/usr/bin/env python3
"""Dependency cycles between the library's files.

Two graphs over the files under src/ and include/:

  include   a -> b when a has `#include "b"` (resolved against a's own
            directory, then src/, then include/).
  file      x.c -> y.c when x.c includes (directly or through other
            headers) a header that declares a function y.c defines, and
            x.c names that function: the .c files that "include each
            other's internals" through a shared header.

Any cycle in either graph is printed (one per strongly connected
component) and the exit status is 1; 0 when both graphs are acyclic.
With --tap the result is TAP for `meson test`.

usage: include_cycles.py [--tap] [--allow A.c:B.c ...] ROOT
       include_cycles.py --self-test   (the checker finds planted cycles)
  --allow A.c:B.c   a known mutual dependency between two .c files that
                    is somebody else's to break: reported, not failed.
"""
import os
import re
import sys

INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
# a function declared in a header: "type so_name(" ... ";" (prototypes only)
DECL_RE = re.compile(r'\b([A-Za-z_]\w*)\s*\([^;{}]*\)\s*(?:__attribute__\s*\(\(.*?\)\)\s*)?;', re.S)
# a function defined in a .c file: at column 0, not static
DEF_RE = re.compile(r'^(?!static\b)(?!typedef\b)[A-Za-z_][\w \t\*]*?\b([A-Za-z_]\w*)\s*\([^;{}]*\)\s*\{',
                    re.M)
COMMENT_RE = re.compile(r'/\*.*?\*/|//[^\n]*', re.S)
STRING_RE = re.compile(r'"(?:\\.|[^"\\\n])*"')
KEYWORDS = {'if', 'for', 'while', 'switch', 'return', 'sizeof', 'defined'}


def strip(text):
    return STRING_RE.sub('""', COMMENT_RE.sub(' ', text))


def files_under(root, subdirs):
    out = []
    for sub in subdirs:
        for d, _, names in os.walk(os.path.join(root, sub)):
            out += [os.path.join(d, n) for n in names if n.endswith(('.c', '.h'))]
    return sorted(out)


def resolve(root, src, inc):
    for base in (os.path.dirname(src), os.path.join(root, 'src'), os.path.join(root, 'include')):
        p = os.path.normpath(os.path.join(base, inc))
        if os.path.isfile(p):
            return p
    return None  # a generated or system file: not ours


def sccs(graph):
    """Tarjan's strongly connected components with more than one node (or
    a self edge)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in graph.get(v, ()):
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def self_test():
    """Plant an include cycle and a file cycle in a scratch tree; the
    checker must report both and pass the same tree without them."""
    import contextlib
    import io
    import tempfile

    def tree(files):
        d = tempfile.mkdtemp()
        for path, body in files.items():
            os.makedirs(os.path.dirname(os.path.join(d, path)), exist_ok=True)
            with open(os.path.join(d, path), 'w') as fp:
                fp.write(body)
        return d

    def run(d):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = main(['x', d])
        return rc, out.getvalue()

    clean = {'src/a/a.h': 'int so_a(void);\n', 'src/a/a.c': '#include "a/a.h"\nint so_a(void) { return 1; }\n',
             'src/b/b.c': '#include "a/a.h"\nint so_b(void) { return so_a(); }\n'}
    inc = dict(clean)
    inc['src/a/a.h'] = '#include "a/c.h"\nint so_a(void);\n'
    inc['src/a/c.h'] = '#include "a/a.h"\n'
    filec = dict(clean)
    filec['src/a/a.h'] = 'int so_a(void);\nint so_b(void);\n'
    filec['src/a/a.c'] = '#include "a/a.h"\nint so_a(void) { return so_b(); }\n'
    ok = True
    rc, out = run(tree(clean))
    ok &= rc == 0
    rc, out = run(tree(inc))
    ok &= rc == 1 and 'include cycle: src/a/a.h -> src/a/c.h' in out
    rc, out = run(tree(filec))
    ok &= rc == 1 and 'file cycle: src/a/a.c uses so_b() of src/b/b.c' in out
    print('self-test', 'passed' if ok else 'FAILED')
    return 0 if ok else 1


def main(argv):
    if '--self-test' in argv:
        return self_test()
    tap = '--tap' in argv
    allow = set()
    args = []
    i = 1
    while i < len(argv):
        a = argv[i]
        if a == '--tap':
            pass
        elif a == '--allow':
            i += 1
            allow.add(frozenset(argv[i].split(':')))
        else:
            args.append(a)
        i += 1
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return 2
    root = os.path.abspath(args[0])
    files = files_under(root, ['src', 'include'])
    text = {f: strip(open(f, encoding='utf-8', errors='replace').read()) for f in files}
    rel = {f: os.path.relpath(f, root) for f in files}

    inc = {f: set() for f in files}
    for f in files:
        for name in INCLUDE_RE.findall(open(f, encoding='utf-8', errors='replace').read()):
            p = resolve(root, f, name)
            if p in inc:
                inc[f].add(p)

    # headers reachable from each .c file
    def reach(f):
        seen, todo = set(), [f]
        while todo:
            for g in inc[todo.pop()]:
                if g not in seen:
                    seen.add(g)
                    todo.append(g)
        return seen

    defined = {}
    for f in files:
        if f.endswith('.c'):
            for name in DEF_RE.findall(text[f]):
                if name not in KEYWORDS:
                    defined.setdefault(name, set()).add(f)
    declared = {}
    for f in files:
        if f.endswith('.h'):
            declared[f] = {n for n in DECL_RE.findall(text[f]) if n not in KEYWORDS}

    dep = {f: set() for f in files if f.endswith('.c')}
    why = {}
    for f in dep:
        words = set(re.findall(r'\b[A-Za-z_]\w*\b', text[f]))
        for h in reach(f):
            for name in declared.get(h, ()) & words:
                for g in defined.get(name, ()):
                    if g != f and g in dep:
                        dep[f].add(g)
                        why.setdefault((f, g), (name, h))

    failures, notes = [], []
    for comp in sccs(inc):
        failures.append('include cycle: ' + ' -> '.join(rel[c] for c in comp))
    for comp in sccs(dep):
        lines = []
        for a in comp:
            for b in sorted(dep[a]):
                if b in comp:
                    name, h = why[(a, b)]
                    lines.append('%s uses %s() of %s (declared in %s)' % (rel[a], name, rel[b], rel[h]))
        names = frozenset(os.path.basename(c) for c in comp)
        msg = 'file cycle: ' + '; '.join(lines)
        (notes if names in allow else failures).append(msg)

    nfile_cycles = len(sccs(dep))
    ninc = len(sccs(inc))
    if tap:
        print('1..2')
        print('%s 1 - no #include cycles among %d files' % ('not ok' if ninc else 'ok', len(files)))
        bad = [m for m in failures if m.startswith('file cycle')]
        print('%s 2 - no .c files that use each other through headers (%d cycles, %d allowed)'
              % ('not ok' if bad else 'ok', nfile_cycles, len(notes)))
        for m in failures + ['allowed ' + n for n in notes]:
            print('# ' + m)
    else:
        for m in failures:
            print(m)
        for n in notes:
            print('allowed ' + n)
        print('%d include cycles, %d file cycles (%d allowed)' % (ninc, nfile_cycles, len(notes)))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
