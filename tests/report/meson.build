# report tests: summary JSON, plots, the plot command
report_png_dep = png_dep  # the decoder the tests check the writer with
report_args = report_png_dep.found() ? ['-DHAVE_LIBPNG'] : []
report_inc = include_directories('..')

test('report_summary',
  executable('test_report_summary', 'test_summary.c',
    include_directories : report_inc, dependencies : swingopt_dep),
  env : test_env, protocol : 'tap', timeout : 30, suite : 'report')
test('report_plot',
  executable('test_report_plot', 'test_plot.c', c_args : report_args,
    include_directories : report_inc, dependencies : [swingopt_dep, report_png_dep]),
  env : test_env, protocol : 'tap', timeout : 120, suite : 'report')
test('report_cli_plot',
  executable('test_report_cli_plot', 'test_cli_plot.c', c_args : report_args,
    include_directories : report_inc, dependencies : [swingopt_dep, report_png_dep]),
  env : test_env, protocol : 'tap', timeout : 120, suite : 'report')
test('report_png_write',
  executable('test_report_png_write', 'test_png_write.c', c_args : ['-DHAVE_LIBPNG'],
    include_directories : report_inc, dependencies : [swingopt_dep, report_png_dep, zlib_dep]),
  env : test_env, protocol : 'tap', timeout : 60, suite : 'report')
test('report_plot_fonts',
  executable('test_report_plot_fonts', 'test_plot_fonts.c',
    include_directories : report_inc, dependencies : [swingopt_dep, dependency('fontconfig')]),
  env : test_env, protocol : 'tap', timeout : 60, suite : 'report')
