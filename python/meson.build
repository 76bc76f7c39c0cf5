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
  ext_sources = files('swingopt_module.c')
  subdir('swingopt')
endif
