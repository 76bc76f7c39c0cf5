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

# The installed shared libswingopt (compiled with hidden visibility): it
# may export only what include/swingopt declares, and the CLI must link
# against it, i.e. use nothing but the public API.
libswingopt_shared = libswingopt.get_shared_lib()
executable('swingopt_shared_cli', cli_sources,
  include_directories : inc,
  link_with : libswingopt_shared,
  dependencies : so_deps,
  install : false)
test('exported_symbols', python3,
     args : [meson.project_source_root() / 'tools/exported_symbols.py', '--tap',
             libswingopt_shared.full_path(), meson.project_source_root() / 'include'],
     depends : libswingopt_shared, protocol : 'tap', suite : 'layering')

# Every public header compiles alone as C++11/17 and C11 (-Wall -Wextra
# -Werror -pedantic), and a C++ program links the library through the
# uninstalled swingopt.pc (issue 15.4).
san_flags = get_option('b_sanitize') == 'none' ? '' : '-fsanitize=' + get_option('b_sanitize')
cxx_prog = find_program('g++', 'c++', required : false)
if cxx_prog.found()
  hdr_env = environment()
  hdr_env.set('SANITIZE_FLAGS', san_flags)
  hdr_env.set('LSAN_OPTIONS', lsan_options)
  test('headers_cxx', find_program('bash'),
       args : [files('headers_cxx.sh'), cxx_prog.full_path(), cc.cmd_array()[0],
               meson.project_source_root() / 'include', meson.project_build_root()],
       env : hdr_env, depends : libswingopt.get_shared_lib(),
       protocol : 'tap', suite : 'layering', timeout : 300)
endif
