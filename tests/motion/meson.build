# motion tables, column mapping, reference swing, data preparation
foreach t : ['test_motion_io', 'test_swing', 'test_smooth', 'test_prepare',
    'test_opensim_smooth', 'test_opensim_io', 'test_compare']
  test(t, executable(t, t + '.c', dependencies : swingopt_dep),
       env : test_env, protocol : 'tap', suite : 'motion', timeout : 120)
endforeach
