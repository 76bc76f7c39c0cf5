default_model_c = custom_target('default_model.c',
  input : meson.project_source_root() / 'problems/leg_model.sd',
  output : 'default_model.c',
  command : [embed, '@INPUT@', '@OUTPUT@', 'so_embedded_model'])
so_sources += [files('sd_parse.c', 'model.c', 'scale.c', 'function.c', 'moving.c', 'osim.c'), default_model_c]
