# Each test program prints TAP ("ok N - ...", "not ok N - ...") and exits
# non-zero on any failure.  tests/run counts the TAP lines.
test_env = environment()
test_env.set('SWINGOPT_SOURCE_ROOT', meson.project_source_root())
test_env.set('SWINGOPT_EXE', swingopt_exe.full_path())
# sanitizer builds (-Db_sanitize=address,undefined) skip the valgrind suite
test_env.set('SWINGOPT_SANITIZE', get_option('b_sanitize'))
# in that build: leaks inside fontconfig/pango/PLplot are not ours; any
# undefined behaviour stops the program (the test then fails)
test_env.set('LSAN_OPTIONS', 'suppressions=' + meson.project_source_root() / 'tests/sanitize/lsan.supp' + ':print_suppressions=0')
test_env.set('UBSAN_OPTIONS', 'print_stacktrace=1:halt_on_error=1')
test_env.set('ASAN_OPTIONS', 'detect_leaks=1:abort_on_error=1')
test_env.set('SWINGOPT_SHARED_DATA', meson.project_source_root() / 'data')

subdir('core')
subdir('layering')
subdir('synth')
subdir('report')
subdir('cli')
subdir('motion')
subdir('track')
subdir('collocate')
subdir('passive')
subdir('sweep')
subdir('lab')
subdir('golden')
subdir('bad_inputs')
subdir('fuzz')
subdir('valgrind')
