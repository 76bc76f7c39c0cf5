# sources of src/task: the task layer (one entry point per task for the CLI,
# problem files, sweeps and the lab)
so_sources += files('task.c', 'task_inverse.c', 'task_forward.c', 'task_passive.c', 'task_track.c',
                    'task_collocate.c', 'task_prepare.c')
