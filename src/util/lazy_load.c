/* Ipopt, PLplot, cairo, libxml2 and fontconfig are loaded with dlopen on the first
 * call of one of their functions (issue 17 item 4).  Linked normally, the
 * dynamic linker maps them and the ~40 libraries they need (MUMPS, LAPACK,
 * gfortran, libstdc++, pango, fontconfig, X11, ICU, ...) at every start and
 * resolves their symbols: about half of the start-up of every command,
 * although most runs never collocate, many never plot and few read an
 * .osim model (libxml2, ICU and libstdc++: about 3 ms).  A plotting
 * command now pays the loading in so_plot_preload (in a thread, while the
 * search runs) and a command that neither plots nor collocates not at all.
 * The shims (lazy_libs.c, generated from the libraries' own headers by
 * tools/lazy_shim.py, so the prototypes are the headers') look the real
 * function up once and call it. */
#include "util/lazy_load.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

static pthread_mutex_t lazy_mu = PTHREAD_MUTEX_INITIALIZER;

void *so_lazy_sym(so_lazy_lib *L, void **cache, const char *name)
{
    void *f = __atomic_load_n(cache, __ATOMIC_ACQUIRE);
    if (f) return f;
    pthread_mutex_lock(&lazy_mu);
    if (!L->handle) {
        L->handle = dlopen(L->soname, RTLD_NOW | RTLD_GLOBAL);
        if (!L->handle) {
            fprintf(stderr, "swingopt: cannot load %s: %s\n", L->soname, dlerror());
            exit(127);
        }
    }
    f = dlsym(L->handle, name);
    if (!f) {
        fprintf(stderr, "swingopt: %s has no function %s: %s\n", L->soname, name, dlerror());
        exit(127);
    }
    __atomic_store_n(cache, f, __ATOMIC_RELEASE);
    pthread_mutex_unlock(&lazy_mu);
    return f;
}
