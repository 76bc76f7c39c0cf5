# Outputs of every command on the built-in data (and the shipped real trial),
# compared with the files the version before the task-layer redesign wrote.
test('golden', find_program('bash'),
     args : [files('golden.sh'), swingopt_exe.full_path(), meson.project_source_root()],
     env : test_env, protocol : 'tap', suite : 'golden', timeout : 300, depends : swingopt_exe,
     is_parallel : false)
