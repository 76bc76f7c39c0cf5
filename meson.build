project('swingopt', 'c',
  version : '0.1.0',
  license : 'BSD-3-Clause',
  meson_version : '>=1.0.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized',
                     'default_library=static'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language : 'c')

# -Dnative=true: code for this machine's CPU, with a*b+c contracted into
# fused multiply-adds (bench/README.md has the measured effect).  Off by
# default: the binaries stay portable, and rounding stays that of separate
# multiplies and adds (tests/golden compares printed digits; with native on
# it compares numbers to a relative 1e-6 instead, see tests/golden).
native_args = ['-march=native', '-ffp-contract=fast']
if get_option('native')
  foreach a : native_args
    if not cc.has_argument(a)
      error('-Dnative=true: the compiler does not accept ' + a)
    endif
  endforeach
  add_project_arguments(native_args, language : 'c')
endif

m_dep = cc.find_library('m')
thread_dep = dependency('threads')
sundials_deps = [
  cc.find_library('sundials_cvodes'),
  cc.find_library('sundials_nvecserial'),
  cc.find_library('sundials_sunmatrixdense'),
  cc.find_library('sundials_sunlinsoldense'),
]
nlopt_dep = dependency('nlopt')
ipopt_dep = dependency('ipopt')
cjson_dep = dependency('libcjson')
plplot_dep = dependency('plplot')
# libpng: the tests decode the PNGs with it; the library writes them with
# zlib alone (src/report/png_write.c)
png_dep = dependency('libpng')
zlib_dep = dependency('zlib')
cairo_dep = dependency('cairo')
inih_dep = dependency('inih')
xml_dep = dependency('libxml-2.0')

inc = include_directories('include', 'src')

# Text files compiled into the library: the default model and the default
# swing, so every command works from any directory.
embed = executable('so-embed', 'tools/embed.c', native : true)

# Ipopt, PLplot, cairo and libxml2: headers only; the library loads them on
# first use (src/util/lazy_load.c, issue 17 item 4: start-up)
lazy_deps = [ipopt_dep.partial_dependency(compile_args : true, includes : true),
             plplot_dep.partial_dependency(compile_args : true, includes : true),
             cairo_dep.partial_dependency(compile_args : true, includes : true),
             xml_dep.partial_dependency(compile_args : true, includes : true),
             dependency('dl')]

so_sources = []
so_deps = [m_dep, thread_dep, sundials_deps, nlopt_dep, cjson_dep,
           lazy_deps, zlib_dep, inih_dep]

subdir('src')

# Only what include/swingopt/*.h declares is exported (the headers push
# default visibility); tests/layering checks the shared library for strays.
# Installed as a shared and a static library with a pkg-config file
# (README "Using the C library"); the programs built here link the static one.
libswingopt = both_libraries('swingopt', so_sources,
  include_directories : inc,
  dependencies : so_deps,
  gnu_symbol_visibility : 'hidden',
  version : meson.project_version(), soversion : '0',
  install : true)

swingopt_dep = declare_dependency(link_with : libswingopt.get_static_lib(),
  include_directories : inc, dependencies : so_deps)

# swingopt.pc: Requires.private names the dependencies Debian ships a .pc
# for; SUNDIALS (no .pc in Debian 12) and libm go to Libs.private.  The
# build's meson-uninstalled/swingopt-uninstalled.pc serves tests/examples.
pkgconfig = import('pkgconfig')
pkgconfig.generate(libswingopt,
  name : 'swingopt',
  description : 'Swing-phase gait simulation and optimisation (planar four-link leg)')

install_subdir('include/swingopt', install_dir : get_option('includedir'))

subdir('src/cli')
# the Python module (issue 16)
subdir('python')
subdir('tests')
if get_option('bench')
  subdir('bench')
endif
