/* The process-wide cancel test (common.h).  Set once by a program before
 * it starts work and read from any thread, so both halves are atomic. */
#include "swingopt/common.h"

#include <stdatomic.h>
#include <stddef.h>

static _Atomic(so_cancel_fn) cancel_fn;
static _Atomic(void *) cancel_user;

void so_set_cancel(so_cancel_fn fn, void *user)
{
    atomic_store(&cancel_user, user);
    atomic_store(&cancel_fn, fn);
}

void so_get_cancel(so_cancel_fn *fn, void **user)
{
    *fn = atomic_load(&cancel_fn);
    *user = atomic_load(&cancel_user);
}

int so_cancel_requested(void)
{
    so_cancel_fn fn = atomic_load(&cancel_fn);
    return fn ? fn(atomic_load(&cancel_user)) != 0 : 0;
}
