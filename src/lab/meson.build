# sources of src/lab: the lab orchestrator (swingopt lab), above the tasks
so_sources += files('lab.c')
