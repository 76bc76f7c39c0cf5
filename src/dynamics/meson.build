so_sources += files('kinematics.c', 'inverse.c', 'mass.c', 'forward.c', 'energy.c', 'complex_step.c', 'planar.c', 'tangent.c')
