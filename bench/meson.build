# Benchmarks (only with -Dbench=true; run them all with `bash bench/run.sh`).
# MuJoCo is a benchmark-only dependency (Debian libmujoco-dev).
mujoco_dep = cc.find_library('mujoco', required : true)
if not cc.has_header('mujoco/mujoco.h')
  error('bench: mujoco/mujoco.h not found (install libmujoco-dev)')
endif

bench_c_args = ['-DBENCH_MJCF="' + meson.current_source_dir() / 'leg.xml' + '"',
                '-DBENCH_BUILDTYPE="' + get_option('buildtype') + '"']

# To add a benchmark: put bench/bench_<name>.c here and add '<name>' to this
# list (extra dependencies, if any, go into bench_extra_deps).  run.sh runs
# every bench_* executable it finds in the build directory.
bench_programs = ['dynamics', 'collocate', 'passive', 'passive_rows', 'spin', 'sweep', 'task_call', 'mumps']
bench_extra_deps = {'spin' : [thread_dep]}

foreach name : bench_programs
  executable('bench_' + name, 'bench_' + name + '.c',
    c_args : bench_c_args,
    dependencies : [swingopt_dep, mujoco_dep, m_dep] + bench_extra_deps.get(name, []),
    install : false)
endforeach
