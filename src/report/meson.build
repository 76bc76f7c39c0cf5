# sources of src/report
so_sources += files('summary.c', 'plot_core.c', 'plot_fonts.c', 'png_write.c', 'plot.c',
                   'plot_collocate.c')
so_sources += files('stick.c', 'lab_steps.c', 'report.c')  # stick figures, the lab's report
