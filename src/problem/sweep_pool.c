/* Sweep points computed in worker processes (issue 17 item 2).
 *
 * Why processes: Ipopt 3.11 with the sequential MUMPS that Debian builds it
 * with is not thread-safe (MUMPS keeps Fortran module state), so
 * src/optimise/collocate.c serialises every Ipopt call with one lock, and
 * worker threads running collocation points queue behind it: --jobs 2 was
 * 0.95x of --jobs 1.  The alternatives were a thread-safe linear solver
 * (none is packaged for Ipopt 3.11 here: ma27/ma57 (HSL) are not free to
 * ship, Pardiso is not in Debian's build, and a different solver would also
 * change every result) or posix_spawn of the same binary (a command line
 * per point, the problem re-read and re-expanded in each process, and the
 * library would depend on finding its own executable).  Forking is simpler
 * and cannot change a result: each worker is a copy of this process with
 * the sweep already read, it runs exactly the code --jobs 1 runs
 * (the run function sweep.c gives), and only the finished row's bytes come back; the
 * parent writes the journal and the CSV as with threads, so the CSV is
 * byte-identical.
 *
 * Protocol, one AF_UNIX stream socket per worker: the parent sends a point
 * index (int32), the worker answers with the row's length (uint32; 0 =
 * out of memory) and its bytes, then waits for the next index; it exits
 * when the socket closes, and dies with the parent (PR_SET_PDEATHSIG).
 * Each of the sweep's worker threads (sweep.c) owns one worker process
 * (slot) and waits on its socket.  A worker that dies (killed, crashed,
 * out of memory) gives end-of-file: its point becomes a failed row whose
 * note says how it died, and a new worker is forked for the slot's next
 * point.  Workers ignore SIGINT and SIGTERM (a Ctrl-C reaches the whole
 * process group): the parent decides, polling the sweep's cancel function
 * every 100 ms while it waits, and on a stop kills the worker (its point
 * is then not done, as an interrupted point is with threads).
 *
 * The first workers are forked by the thread that runs the sweep before any
 * worker thread exists.  A replacement is forked from a worker thread; the
 * child then only touches the read-only sweep and memory it allocates
 * (glibc's malloc is reset across fork), never a lock another thread may
 * have held. */
#define _GNU_SOURCE
#include "sweep_internal.h"

#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct slot {
    pid_t pid;                /* 0: none running */
    int fd;                   /* parent's end of the socket, -1: none */
} slot;

struct so_sweep_procs {
    const so_sweep *s;
    so_sweep_row_fn run;
    so_sweep_failed_fn failed;
    int n;
    slot *slot;
    pthread_mutex_t mu;       /* held while a socket is made and a worker forked */
};

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n) {
        ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n) {
        ssize_t r = read(fd, p, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return -1;
        p += r;
        n -= (size_t)r;
    }
    return 0;
}

static void worker_main(const so_sweep_procs *pp, int fd, pid_t parent)
{
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    sigset_t none;
    sigemptyset(&none);
    pthread_sigmask(SIG_SETMASK, &none, NULL);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(0); /* the parent died before prctl */
    for (;;) {
        int32_t i;
        if (read_all(fd, &i, sizeof i)) _exit(0);
        char *row = pp->run(pp->s, i);
        uint32_t len = row ? (uint32_t)strlen(row) : 0;
        if (write_all(fd, &len, sizeof len) || (len && write_all(fd, row, len))) _exit(0);
        free(row);
    }
}

/* A worker for slot k (the lock held). */
static int spawn(so_sweep_procs *pp, int k)
{
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv)) return -1;
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(sv[0]);
        close(sv[1]);
        return -1;
    }
    if (pid == 0) {
        /* the other workers' sockets: a copy here would hide their deaths */
        for (int j = 0; j < pp->n; j++)
            if (pp->slot[j].fd >= 0) close(pp->slot[j].fd);
        close(sv[0]);
        worker_main(pp, sv[1], parent);
        _exit(0);
    }
    close(sv[1]);
    pp->slot[k].pid = pid;
    pp->slot[k].fd = sv[0];
    return 0;
}

/* Close slot k's socket and reap its worker; *status its wait status (or
 * -1 if it could not be had).  The close is under the lock, so that a fork
 * in another thread sees every socket it must close. */
static void reap(so_sweep_procs *pp, int k, int kill_it, int *status)
{
    slot *sl = &pp->slot[k];
    pthread_mutex_lock(&pp->mu);
    if (sl->fd >= 0) close(sl->fd);
    sl->fd = -1;
    pthread_mutex_unlock(&pp->mu);
    int st = -1;
    if (sl->pid > 0) {
        if (kill_it) kill(sl->pid, SIGKILL);
        while (waitpid(sl->pid, &st, 0) < 0 && errno == EINTR) {
        }
    }
    sl->pid = 0;
    if (status) *status = st;
}

so_sweep_procs *so__sweep_procs_start(const so_sweep *s, int n, so_sweep_row_fn run,
                                      so_sweep_failed_fn failed, so_error *err)
{
    so_sweep_procs *pp = calloc(1, sizeof *pp);
    if (pp) pp->slot = calloc((size_t)n, sizeof *pp->slot);
    if (!pp || !pp->slot) {
        free(pp);
        so_error_set(err, SO_EENV, "out of memory");
        return NULL;
    }
    pp->s = s;
    pp->run = run;
    pp->failed = failed;
    pp->n = n;
    for (int k = 0; k < n; k++) pp->slot[k].fd = -1;
    pthread_mutex_init(&pp->mu, NULL);
    fflush(NULL); /* nothing buffered twice */
    for (int k = 0; k < n; k++)
        if (spawn(pp, k)) {
            so_error_set(err, SO_ENUMERIC, "cannot start worker process %d of %d: %s", k + 1, n,
                         strerror(errno));
            so__sweep_procs_stop(pp);
            return NULL;
        }
    return pp;
}

void so__sweep_procs_stop(so_sweep_procs *pp)
{
    if (!pp) return;
    /* closing the socket ends an idle worker; one still computing (after a
     * stop) is killed */
    for (int k = 0; k < pp->n; k++) {
        if (pp->slot[k].fd >= 0) shutdown(pp->slot[k].fd, SHUT_RDWR);
        reap(pp, k, 0, NULL);
    }
    pthread_mutex_destroy(&pp->mu);
    free(pp->slot);
    free(pp);
}

/* Wait until fd is readable; 1 when it is, 0 when cancel said stop. */
static int wait_readable(int fd, so_cancel_fn cancel, void *cu)
{
    for (;;) {
        struct pollfd p = {.fd = fd, .events = POLLIN};
        int r = poll(&p, 1, 100);
        if (r > 0) return 1;
        if (r < 0 && errno != EINTR) return 1; /* the read will say */
        if (cancel && cancel(cu)) return 0;
    }
}

static char *died_row(so_sweep_procs *pp, int k, int i, pid_t pid, int kill_it)
{
    int st;
    reap(pp, k, kill_it, &st);
    char note[256];
    if (st != -1 && WIFSIGNALED(st))
        snprintf(note, sizeof note, "the worker process (pid %d) computing this point was killed by "
                 "signal %d (%s)", (int)pid, WTERMSIG(st), strsignal(WTERMSIG(st)));
    else if (st != -1 && WIFEXITED(st))
        snprintf(note, sizeof note, "the worker process (pid %d) computing this point exited with "
                 "status %d", (int)pid, WEXITSTATUS(st));
    else
        snprintf(note, sizeof note, "the worker process (pid %d) computing this point stopped answering",
                 (int)pid);
    return pp->failed(pp->s, i, note);
}

char *so__sweep_procs_point(so_sweep_procs *pp, int k, int i, so_cancel_fn cancel, void *cu,
                            int *interrupted)
{
    *interrupted = 0;
    slot *sl = &pp->slot[k];
    if (sl->fd < 0) {
        pthread_mutex_lock(&pp->mu);
        int bad = spawn(pp, k);
        pthread_mutex_unlock(&pp->mu);
        if (bad) {
            char note[256];
            snprintf(note, sizeof note, "cannot start a worker process: %s", strerror(errno));
            return pp->failed(pp->s, i, note);
        }
    }
    pid_t pid = sl->pid;
    int32_t ix = i;
    if (write_all(sl->fd, &ix, sizeof ix)) return died_row(pp, k, i, pid, 1);
    if (!wait_readable(sl->fd, cancel, cu)) {
        reap(pp, k, 1, NULL);
        *interrupted = 1;
        return NULL;
    }
    uint32_t len;
    if (read_all(sl->fd, &len, sizeof len)) return died_row(pp, k, i, pid, 1);
    if (len == 0) return NULL; /* out of memory in the worker */
    char *row = malloc((size_t)len + 1);
    if (!row) {
        reap(pp, k, 1, NULL);
        return NULL;
    }
    if (read_all(sl->fd, row, len)) {
        free(row);
        return died_row(pp, k, i, pid, 1);
    }
    row[len] = '\0';
    return row;
}
