default_model_c = custom_target('default_model.c',
  input : meson.project_source_root() / 'problems/leg_model.sd',
  output : 'default_model.c',
  command : [embed, '@INPUT@', '@OUTPUT@', 'so_embedded_model'])
so_sources += [files('joint.c', 'build.c', 'sd_parse.c', 'model.c', 'role.c', 'scale.c', 'dof_list.c',
                     'function.c', 'moving.c', 'osim.c'), default_model_c]
