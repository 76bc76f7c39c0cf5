/* so_passive's threads change how the work is shared, never the result:
 * the same search on the built-in data with 1, 2 and 20 threads finds the
 * same minima (count, points, objectives, start counts) and the same best
 * point.  The search has more local searches (starts) than the old cap of
 * 16 jobs per wave, so a queue that dropped jobs (which then kept
 * objective 0 and showed up as a fake minimum) fails here.  Threads
 * outside 1..SO_PASSIVE_MAX_THREADS are refused. */
#include "../tap.h"

#include "swingopt/model.h"
#include "swingopt/passive.h"
#include "swingopt/swing.h"

#include <string.h>

/* The serial hook (so_passive_opts.serial): when it is called, as seen
 * from the progress lines before it (the stage lines come from the
 * calling thread: grid, each local search, polish) */
typedef struct hook_log {
    int lines, local_lines, polish_lines;   /* progress lines so far */
    int calls, local_at_call, polish_at_call, lines_at_call;
} hook_log;

static void log_line(const char *line, void *user)
{
    hook_log *h = user;
    h->lines++;
    if (!strncmp(line, "local search", 12)) h->local_lines++;
    if (!strncmp(line, "polish", 6)) h->polish_lines++;
}

static void log_serial(void *user)
{
    hook_log *h = user;
    h->calls++;
    h->local_at_call = h->local_lines;
    h->polish_at_call = h->polish_lines;
    h->lines_at_call = h->lines;
}

static int run_logged(const so_model *m, const so_traj *s, int threads, hook_log *h, so_passive_result *r,
                      so_error *err)
{
    so_passive_opts o;
    so_passive_defaults(m, &o, err);
    o.threads = threads;
    memset(h, 0, sizeof *h);
    o.progress = log_line;
    o.progress_user = h;
    o.serial = log_serial;
    o.serial_user = h;
    return so_passive(m, s, &o, r, err);
}

static int run(const so_model *m, const so_traj *s, int threads, so_passive_result *r, so_error *err)
{
    so_passive_opts o;
    so_passive_defaults(m, &o, err);
    o.grid = 9;           /* 81 points: room for 20 well-separated starts */
    o.min_starts = 20;
    o.max_starts = 20;
    o.maxeval = 20;       /* short local searches: the test is about sharing them out */
    o.set |= SO_PASSIVE_SET_GRID | SO_PASSIVE_SET_MIN_STARTS | SO_PASSIVE_SET_MAXEVAL;
    o.threads = threads;
    return so_passive(m, s, &o, r, err);
}

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        tap_ok(0, "built-in model and swing: %s", err.msg);
        return tap_done();
    }
    static const int threads[3] = {1, 2, 20};
    so_passive_result r[3];
    int rc[3];
    for (int k = 0; k < 3; k++) {
        memset(&r[k], 0, sizeof r[k]);
        rc[k] = run(m, s, threads[k], &r[k], &err);
        tap_ok(rc[k] == SO_OK || rc[k] == SO_ENUMERIC, "%d threads: the search ran (rc %d: %s)",
               threads[k], rc[k], rc[k] ? err.msg : "");
    }
    tap_ok(r[0].local_searches > 16, "%d local searches (more than 16, the old cap per wave)",
           r[0].local_searches);
    for (int k = 1; k < 3; k++) {
        const so_passive_result *a = &r[0], *b = &r[k];
        tap_ok(a->local_searches == b->local_searches && a->sim_grid == b->sim_grid &&
                   a->sim_local == b->sim_local,
               "%d threads: %d local searches, %d grid and %d local simulations (1 thread: %d, %d, %d)",
               threads[k], b->local_searches, b->sim_grid, b->sim_local, a->local_searches, a->sim_grid,
               a->sim_local);
        tap_ok(a->local_minima == b->local_minima, "%d threads: %d minima (1 thread: %d)", threads[k],
               b->local_minima, a->local_minima);
        double dp = 0, df = 0;
        int starts = 1;
        for (int q = 0; q < a->local_minima && q < b->local_minima; q++) {
            for (int j = 0; j < a->nfree; j++) {
                int i = a->free_dof[j];
                dp = fmax(dp, fabs(a->minima[q].p[i] - b->minima[q].p[i]));
            }
            df = fmax(df, fabs(a->minima[q].objective - b->minima[q].objective));
            starts &= a->minima[q].starts == b->minima[q].starts;
        }
        tap_ok(dp <= 1e-12 && df == 0 && starts,
               "%d threads: the same minima (max |dp| %.3g rad/s, max |df| %.3g rad^2, start counts %s)",
               threads[k], dp, df, starts ? "equal" : "differ");
        tap_ok(a->objective == b->objective, "%d threads: the same best objective (%.17g, 1 thread %.17g)",
               threads[k], b->objective, a->objective);
    }
    int positive = 1;
    for (int q = 0; q < r[2].local_minima; q++) positive &= r[2].minima[q].objective > 0;
    tap_ok(positive, "20 threads: every minimum has a positive objective (no job left unrun)");
    for (int k = 0; k < 3; k++) so_passive_result_free(&r[k]);

    /* the serial hook: once, after every local search and before the
     * polish, with the grid and local searches on two threads; never on
     * one (the caller's side work may start at once then) */
    for (int nt = 1; nt <= 2; nt++) {
        hook_log h;
        so_passive_result hr;
        memset(&hr, 0, sizeof hr);
        int hrc = run_logged(m, s, nt, &h, &hr, &err);
        if (nt == 2)
            tap_ok(hrc == SO_OK && h.calls == 1 && h.local_at_call == hr.local_searches && h.local_lines == hr.local_searches &&
                       h.polish_at_call == 0 && h.polish_lines > 0 && h.lines > h.lines_at_call,
                   "2 threads: the serial hook called %d time(s), after %d of %d local searches' lines and %d "
                   "polish lines (of %d)", h.calls, h.local_at_call, hr.local_searches, h.polish_at_call,
                   h.polish_lines);
        else
            tap_ok(hrc == SO_OK && h.calls == 0 && h.polish_lines > 0,
                   "1 thread: the serial hook not called (%d calls)", h.calls);
        so_passive_result_free(&hr);
    }

    so_passive_opts o;
    so_passive_defaults(m, &o, &err);
    o.threads = SO_PASSIVE_MAX_THREADS + 1;
    so_passive_result bad;
    memset(&bad, 0, sizeof bad);
    int brc = so_passive(m, s, &o, &bad, &err);
    tap_ok(brc == SO_EINPUT && strstr(err.msg, "threads"), "threads %d refused: %s",
           SO_PASSIVE_MAX_THREADS + 1, err.msg);
    so_passive_result_free(&bad);
    char big[16];
    snprintf(big, sizeof big, "%d", SO_PASSIVE_MAX_THREADS + 1);
    brc = so_passive_option(&o, m, "threads", big, NULL, 0, &err);
    tap_ok(brc == SO_EINPUT && strstr(err.msg, "threads must be 1..64"), "option threads=%s: %s", big,
           err.msg);
    brc = so_passive_option(&o, m, "threads", "20", NULL, 0, &err);
    tap_ok(brc == SO_OK && o.threads == 20, "option threads=20 accepted");
    so_traj_delete(s);
    so_model_free(m);
    return tap_done();
}
