bash = find_program('bash')
test('cli_core', bash, args : [files('test_core_cli.sh')], env : test_env,
     protocol : 'tap', suite : 'cli', timeout : 120, depends : swingopt_exe)
test('cli_opensim', bash, args : [files('test_opensim_cli.sh')], env : test_env,
     protocol : 'tap', suite : 'cli', timeout : 120, depends : swingopt_exe)
# issue 14: real trials (tolerant readers, swing ends, lab options)
test('cli_trials', bash, args : [files('test_trials_cli.sh')], env : test_env,
     protocol : 'tap', suite : 'cli', timeout : 300, depends : swingopt_exe)
