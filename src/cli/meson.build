cli_sources = files('main.c', 'cli_util.c', 'cli_task.c', 'interrupt.c',
  'cmd_model.c',
  'cmd_plot.c', 'cmd_synth.c',
  'cmd_run.c', 'cmd_sweep.c', 'cmd_merge.c', 'cmd_lab.c',
  'cmd_compare.c')

swingopt_exe = executable('swingopt', cli_sources,
  include_directories : inc,
  dependencies : swingopt_dep,
  install : true)
