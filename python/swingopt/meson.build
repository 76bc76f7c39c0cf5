# Built here so that build/python/swingopt holds _swingopt*.so beside a copy
# of __init__.py: PYTHONPATH=build/python imports the uninstalled package.
swingopt_ext = py.extension_module('_swingopt', ext_sources,
  dependencies : [swingopt_dep, py_dep],
  include_directories : include_directories(numpy_inc),
  install_dir : py_install_dir,
  install_tag : 'python-runtime',
  install : true)
install_data('__init__.py', install_dir : py_install_dir, install_tag : 'python-runtime')
import('fs').copyfile('__init__.py')
