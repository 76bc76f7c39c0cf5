# examples/ built with the uninstalled swingopt.pc and run (issue 15.4).
ex_env = environment()
ex_env.set('SANITIZE_FLAGS', san_flags)
ex_env.set('LSAN_OPTIONS', lsan_options)
test('examples', find_program('bash'),
     args : [files('run_examples.sh'), meson.project_source_root(), meson.project_build_root(),
             swingopt_exe.full_path(), cc.cmd_array()[0]],
     env : ex_env, depends : [libswingopt.get_shared_lib(), libswingopt.get_static_lib(), swingopt_exe],
     protocol : 'tap', suite : 'examples', timeout : 300)
