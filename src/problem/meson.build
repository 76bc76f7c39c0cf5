# sources of src/problem: problem files, sweeps
so_sources += files('ptext.c', 'problem_util.c', 'problem.c', 'resources.c', 'model_change.c',
                    'sweep.c', 'sweep_csv.c', 'sweep_plot.c', 'sweep_pool.c')
# the heat map lives with the other plots (src/report) but is registered
# here, so src/report/meson.build stays its owner's
so_sources += files('../report/plot_heatmap.c')
