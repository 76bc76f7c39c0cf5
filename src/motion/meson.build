# sources of src/motion
# The synthetic default swing: data/gait_swing.mot (made by `swingopt synth`
# from the landmarks in synth.c) compiled in as so_embedded_swing.
default_swing_c = custom_target('default_swing.c',
  input : meson.project_source_root() / 'data/gait_swing.mot',
  output : 'default_swing.c',
  command : [embed, '@INPUT@', '@OUTPUT@', 'so_embedded_swing'])
so_sources += [files('synth.c'), default_swing_c]
# motion tables, column mapping, the reference swing, data preparation
so_sources += files('motion.c', 'motion_read.c', 'motion_write.c', 'columns.c',
  'swing.c', 'traj.c', 'swing_default.c', 'spline.c', 'filter.c', 'events.c', 'prepare.c',
  'compare.c')
