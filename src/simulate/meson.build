so_sources += files('simulate.c', 'sim_options.c')
