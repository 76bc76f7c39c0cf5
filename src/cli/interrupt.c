/* SIGINT/SIGTERM for the command-line program: the first signal sets a
 * flag that the commands hand to the library as a cancel function
 * (so_cancel_fn, common.h); a second one ends the process. */
#include "cli.h"

#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static atomic_int interrupted;  /* lock-free on every target we build for */
static atomic_llong first_ns;   /* CLOCK_MONOTONIC time of the first signal, 0: none */

/* One interruption often arrives twice within microseconds: timeout(1),
 * job schedulers and wrapper scripts signal the process and its process
 * group, and two threads may take one each.  So only a signal that comes
 * at least half a second after the first one means "stop at once". */
#define SAME_INTERRUPTION_NS 500000000LL

static const char default_msg[] =
    "\nswingopt: interrupted: stopping at the next check, keeping the best result so far "
    "(signal again to stop at once)\n";
static const char *msg = default_msg;
static size_t msg_len = sizeof default_msg - 1;

static void on_signal(int sig)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts); /* async-signal-safe */
    long long now = (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec, first = 0;
    if (now <= 0) now = 1;
    if (!atomic_compare_exchange_strong(&first_ns, &first, now)) {
        if (now - first >= SAME_INTERRUPTION_NS) _exit(SO_EINTERRUPT);
        return; /* the same interruption delivered twice */
    }
    atomic_store(&interrupted, sig);
    ssize_t r = write(STDERR_FILENO, msg, msg_len);
    (void)r;
}

void cli_interrupt_install(const char *message)
{
    msg = message ? message : default_msg;
    msg_len = strlen(msg);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cli_cancelled(void *user)
{
    (void)user;
    return atomic_load(&interrupted) != 0;
}
