# Layering checks on the sources themselves (tools/include_cycles.py,
# tools/exported_symbols.py).
python3 = find_program('python3')
cycles = meson.project_source_root() / 'tools/include_cycles.py'
# report.c uses lab.c's step names and lab.c calls so_lab_report: lab.c is
# being rewritten elsewhere (issue 11); the cycle is reported, not failed.
test('include_cycles', python3,
     args : [cycles, '--tap', '--allow', 'lab.c:report.c', meson.project_source_root()],
     protocol : 'tap', suite : 'layering')
test('include_cycles_selftest', python3, args : [cycles, '--self-test'], suite : 'layering')
