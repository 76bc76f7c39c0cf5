# direct collocation (src/optimise/collocate*.c, swingopt collocate)
foreach t : ['test_colloc_deriv', 'test_colloc_track', 'test_colloc_order']
  test(t, executable(t, t + '.c', dependencies : swingopt_dep,
                     include_directories : include_directories('../../src/optimise')),
       env : test_env, protocol : 'tap', suite : 'collocate', timeout : 300)
endforeach
test('test_colloc_cli', executable('test_colloc_cli', 'test_colloc_cli.c', dependencies : swingopt_dep),
     env : test_env, protocol : 'tap', suite : 'collocate', timeout : 300, depends : swingopt_exe)
test('ipopt_options', find_program('bash'), args : [files('test_ipopt_options.sh')], env : test_env,
     protocol : 'tap', suite : 'collocate', timeout : 300, depends : swingopt_exe)
