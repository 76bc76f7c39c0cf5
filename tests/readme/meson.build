# Every command of the README, in order, in a fresh copy of the repository
# (issue 15.1).
test('readme', find_program('bash'),
     args : [files('run_readme.sh'), meson.project_source_root(), swingopt_exe.full_path(),
             meson.project_build_root()],
     env : test_env, depends : [swingopt_exe, libswingopt.get_shared_lib()],
     protocol : 'tap', suite : 'readme', timeout : 900, is_parallel : false)
