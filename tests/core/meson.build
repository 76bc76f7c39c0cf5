foreach t : ['test_dynamics', 'test_sd_parse', 'test_simulate', 'test_joints3d', 'test_osim', 'test_tangent']
  test(t, executable(t, t + '.c', dependencies : swingopt_dep),
       env : test_env, protocol : 'tap', suite : 'core')
endforeach

# MuJoCo equivalence (optional): built against libmujoco when it is there,
# else the program reports a TAP skip.
core_mujoco = cc.find_library('mujoco', required : false)
core_mujoco_args = []
core_mujoco_deps = [swingopt_dep]
if core_mujoco.found() and cc.has_header('mujoco/mujoco.h')
  core_mujoco_args = ['-DSO_TEST_HAVE_MUJOCO=1']
  core_mujoco_deps += core_mujoco
endif
test('test_mujoco', executable('test_mujoco', 'test_mujoco.c', c_args : core_mujoco_args,
                               dependencies : core_mujoco_deps),
     env : test_env, protocol : 'tap', suite : 'core')
