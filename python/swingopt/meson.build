# Built here so that build/python/swingopt holds _swingopt*.so beside a copy
# of __init__.py: PYTHONPATH=build/python imports the uninstalled package.
swingopt_ext = py.extension_module('_swingopt', ext_sources,
  dependencies : [swingopt_dep, py_dep],
  include_directories : include_directories(numpy_inc),
  subdir : 'swingopt',
  install : true)
py.install_sources('__init__.py', subdir : 'swingopt')
import('fs').copyfile('__init__.py')
