# The Python bindings (issue 16): the extension module _swingopt over the
# task layer and the package swingopt that wraps it, installed into the
# interpreter's site directory (/usr/local/lib/python3/dist-packages for
# Debian's python3 with prefix /usr/local).  Built when a python3 with its
# headers and numpy is found (option python: auto, enabled, disabled).
python_ok = false
py_mod = import('python')
if not get_option('python').disabled()
py = py_mod.find_installation(get_option('python-exe'), modules : ['numpy'], required : false)
if not py.found() and get_option('python-exe') == 'python3'
  # a python3 earlier on PATH (pyenv, a virtualenv) may lack numpy: Debian's
  py = py_mod.find_installation('/usr/bin/python3', modules : ['numpy'], required : false)
endif
py_dep = py.found() ? py.dependency(required : false) : disabler()
if get_option('python').enabled() and not (py.found() and py_dep.found())
  error('-Dpython=enabled: no python3 with its headers (python3-dev) and numpy (python3-numpy)')
endif
python_ok = py.found() and py_dep.found()
endif
if python_ok
  numpy_inc = run_command(py, '-c', 'import numpy; print(numpy.get_include())',
                          check : true).stdout().strip()
  # Installed where this interpreter looks under the prefix: for Debian's
  # python3 and prefix /usr/local that is /usr/local/lib/python3.11/
  # dist-packages (meson's default, /usr/local/lib/python3/dist-packages,
  # is not on Debian's sys.path); else meson's choice.
  py_site = run_command(py, '-c', '''import site, sys
p = [d for d in site.getsitepackages() if d.startswith(sys.argv[1].rstrip("/") + "/")]
print(p[0] if p else "")''', get_option('prefix'), check : true).stdout().strip()
  py_install_dir = (py_site != '' ? py_site : py.get_install_dir()) / 'swingopt'
  ext_sources = files('swingopt_module.c')
  subdir('swingopt')
endif

# The pytest suite (python/tests) as one meson test whose TAP lines (one per
# pytest test, from python/tests/conftest.py) scripts/count_tests.py counts.
# Under -Db_sanitize the module would need libasan preloaded into python3,
# which is fragile: that build reports the suite as skipped, with the reason.
if python_ok
  py_test_env = environment()
  py_test_env.set('PYTHONPATH', meson.current_build_dir())
  py_test_env.set('PYTHONDONTWRITEBYTECODE', '1')
  py_test_env.set('SWINGOPT_SOURCE_ROOT', meson.project_source_root())
  py_test_env.set('SWINGOPT_EXE', swingopt_exe.full_path())
  has_pytest = run_command(py, '-c', 'import pytest', check : false).returncode() == 0
  if get_option('b_sanitize') != 'none'
    test('pytest', py, args : ['-c', 'print("ok 1 - python tests # SKIP not run in the sanitizer build: ' +
                               'the module would need libasan preloaded into python3")'],
         suite : 'python')
  elif not has_pytest
    test('pytest', py, args : ['-c', 'print("ok 1 - python tests # SKIP pytest is not installed (python3-pytest)")'],
         suite : 'python')
  else
    test('pytest', py,
         args : ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.current_source_dir() / 'tests'],
         env : py_test_env, depends : swingopt_ext, suite : 'python', timeout : 900)
  endif
endif
