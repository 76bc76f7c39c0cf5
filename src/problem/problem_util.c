/* Small helpers of the problem layer. */
#include "problem_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- metrics and names ------------------------------------------------------- */

int so_metric_index(so_task t, const char *name)
{
    const char *const *names;
    int n = so_task_metrics_names(t, &names);
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name)) return i;
    return -1;
}

void so_run_result_free(so_run_result *r)
{
    if (!r) return;
    so_motion_free(r->motion);
    r->motion = NULL;
}

