# passive swing search (src/optimise/passive.c, ligament.c, swingopt passive)
test('test_passive', executable('test_passive', 'test_passive.c', dependencies : swingopt_dep),
     env : test_env, protocol : 'tap', suite : 'passive', timeout : 300)
test('test_passive_cli', executable('test_passive_cli', 'test_passive_cli.c', dependencies : swingopt_dep),
     env : test_env, protocol : 'tap', suite : 'passive', timeout : 600)
test('test_passive_options', executable('test_passive_options', 'test_passive_options.c',
                                        dependencies : swingopt_dep),
     env : test_env, protocol : 'tap', suite : 'passive', timeout : 30)
test('test_passive_threads', executable('test_passive_threads', 'test_passive_threads.c',
                                        dependencies : swingopt_dep),
     env : test_env, protocol : 'tap', suite : 'passive', timeout : 600)
