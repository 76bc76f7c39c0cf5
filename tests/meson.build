# Each test program prints TAP ("ok N - ...", "not ok N - ...") and exits
# non-zero on any failure.  tests/run counts the TAP lines.
test_env = environment()
test_env.set('SWINGOPT_SOURCE_ROOT', meson.project_source_root())
test_env.set('SWINGOPT_EXE', swingopt_exe.full_path())
# sanitizer builds (-Db_sanitize=address,undefined) skip the valgrind suite
test_env.set('SWINGOPT_SANITIZE', get_option('b_sanitize'))
test_env.set('SWINGOPT_NATIVE', get_option('native') ? '1' : '0')
# in that build: leaks inside fontconfig/pango/PLplot are not ours; any
# undefined behaviour stops the program (the test then fails).
# intercept_tls_get_addr=0: GCC 12's LeakSanitizer guesses the bounds of a
# dlopen-ed library's thread-local block from the 16 bytes before it when
# the block lies 16 bytes past a page boundary (a glibc 2.19 layout); with
# glibc >= 2.25 the block comes from malloc, those bytes are ASan's chunk
# header, and the tracer scans a nonsense range and dies with signal 11 at
# exit (seen after the figure's libraries were loaded: a 4-byte block read
# as 0xc04..0x400001d06).  Known upstream: google/sanitizers#1322, fixed in
# LLVM's runtime in 2023, not in GCC 12.  Leak checking stays on; only the
# dynamic TLS of dlopen-ed libraries (ours is linked, not dlopen-ed) is
# not scanned.
lsan_options = 'suppressions=' + meson.project_source_root() / 'tests/sanitize/lsan.supp' + ':print_suppressions=0:intercept_tls_get_addr=0'
test_env.set('LSAN_OPTIONS', lsan_options)
test_env.set('UBSAN_OPTIONS', 'print_stacktrace=1:halt_on_error=1')
test_env.set('ASAN_OPTIONS', 'detect_leaks=1:abort_on_error=1')
test_env.set('SWINGOPT_SHARED_DATA', meson.project_source_root() / 'data')

subdir('core')
subdir('layering')
subdir('examples')
subdir('readme')
subdir('synth')
subdir('report')
subdir('cli')
subdir('opensim')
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
