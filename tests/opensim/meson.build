# Agreement with OpenSim on the shipped trial and the commands with the
# subject's .osim model (data/opensim-gait10dof).
foreach t : ['test_id_agreement', 'test_osim_commands']
  test(t, bash, args : [files(t + '.sh')], env : test_env,
       protocol : 'tap', suite : 'opensim', timeout : 300, depends : swingopt_exe)
endforeach
