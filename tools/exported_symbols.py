#!/usr/bin/env python3
"""Symbols a shared libswingopt exports that no public header declares.

usage: exported_symbols.py [--tap] LIBRARY.so INCLUDE_DIR

Lists the dynamic symbols LIBRARY defines (`nm -D --defined-only`) and
compares them with the identifiers in INCLUDE_DIR/swingopt/*.h.  Every
exported name must appear in a public header: anything else is an internal
function or table that should be static or hidden.  Exit status 1 and the
names when there are any; with --tap, TAP output (a skip when nm is not
installed).
"""
import glob
import os
import re
import shutil
import subprocess
import sys

# defined by the linker, not by our code
LINKER = {'_init', '_fini', '_edata', '_end', '__bss_start'}
COMMENT_RE = re.compile(r'/\*.*?\*/|//[^\n]*', re.S)


def exported(lib):
    out = subprocess.run(['nm', '-D', '--defined-only', lib], check=True,
                         capture_output=True, text=True).stdout
    names = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[1] in 'TDBRVWGSi' and parts[1] != 'U':
            name = parts[2].split('@')[0]
            # AddressSanitizer's one-definition-rule marker of a global
            # variable: stands for that variable
            if name.startswith('__odr_asan.'):
                name = name[len('__odr_asan.'):]
            if name not in LINKER:
                names.add(name)
    return names


def declared(include_dir):
    names = set()
    for h in glob.glob(os.path.join(include_dir, 'swingopt', '*.h')):
        text = COMMENT_RE.sub(' ', open(h, encoding='utf-8').read())
        names |= set(re.findall(r'\b[A-Za-z_]\w*\b', text))
    return names


def main(argv):
    tap = '--tap' in argv
    args = [a for a in argv[1:] if a != '--tap']
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    if not shutil.which('nm'):
        if tap:
            print('1..0 # SKIP nm (binutils) is not installed')
            return 0
        sys.stderr.write('exported_symbols.py: nm not found\n')
        return 77
    lib, include_dir = args
    exp = exported(lib)
    stray = sorted(exp - declared(include_dir))
    if tap:
        print('1..2')
        print('%s 1 - %s exports symbols (%d)' % ('ok' if exp else 'not ok', os.path.basename(lib),
                                                len(exp)))
        print('%s 2 - every exported symbol is declared in a public header (%d are not)'
              % ('not ok' if stray else 'ok', len(stray)))
        for s in stray:
            print('# not in include/swingopt: ' + s)
    else:
        for s in stray:
            print(s)
        print('%d exported, %d not declared in %s/swingopt/*.h' % (len(exp), len(stray), include_dir))
    return 1 if stray else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
