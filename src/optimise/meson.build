# sources of src/optimise
so_sources += files('collocate.c', 'collocate_verify.c', 'collocate_options.c',
                    'ipopt_options_file.c')
so_sources += files('track.c', 'track_options.c')
so_sources += files('passive.c', 'passive_options.c', 'ligament.c')
