/* Libraries loaded on first use (lazy_load.c; the functions that use this
 * are generated into lazy_libs.c by tools/lazy_shim.py). */
#ifndef SWINGOPT_LAZY_LOAD_H
#define SWINGOPT_LAZY_LOAD_H

typedef struct so_lazy_lib {
    const char *soname;
    void *handle;
} so_lazy_lib;

#define SO_LAZY_LIB(soname) {soname, 0}

/* The address of function name in L, loading L on the first call (from
 * any thread); *cache keeps it.  A library or function that cannot be had
 * ends the program with a message naming it (as the dynamic linker does
 * for a library missing at start-up). */
void *so_lazy_sym(so_lazy_lib *L, void **cache, const char *name);

#endif
