foreach t : ['test_dynamics', 'test_sd_parse', 'test_simulate', 'test_osim']
  test(t, executable(t, t + '.c', dependencies : swingopt_dep),
       env : test_env, protocol : 'tap', suite : 'core')
endforeach
