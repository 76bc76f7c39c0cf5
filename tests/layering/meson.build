# Layering checks on the sources themselves (tools/include_cycles.py,
# tools/exported_symbols.py).
python3 = find_program('python3')
cycles = meson.project_source_root() / 'tools/include_cycles.py'
# No cycle is allowed (the lab's step names live in src/report/lab_steps.c,
# so report.c no longer calls into the lab).
test('include_cycles', python3,
     args : [cycles, '--tap', meson.project_source_root()],
     protocol : 'tap', suite : 'layering')
test('include_cycles_selftest', python3, args : [cycles, '--self-test'], suite : 'layering')

# A shared libswingopt from the same objects (compiled with hidden
# visibility): it may export only what include/swingopt declares, and the
# CLI must link against it, i.e. use nothing but the public API.
libswingopt_shared = shared_library('swingopt_shared',
  objects : libswingopt.extract_all_objects(recursive : true),
  dependencies : so_deps,
  install : false)
executable('swingopt_shared_cli', cli_sources,
  include_directories : inc,
  link_with : libswingopt_shared,
  dependencies : so_deps,
  install : false)
test('exported_symbols', python3,
     args : [meson.project_source_root() / 'tools/exported_symbols.py', '--tap',
             libswingopt_shared.full_path(), meson.project_source_root() / 'include'],
     depends : libswingopt_shared, protocol : 'tap', suite : 'layering')
