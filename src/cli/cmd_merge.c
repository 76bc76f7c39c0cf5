/* swingopt merge: join the shard CSVs of a sweep into the single-run result. */
#include "cli.h"
#include "swingopt/sweep.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

#define CMD "merge"

static void help(void)
{
    printf(
        "usage: swingopt merge --out FILE.csv [--allow-partial] SHARD.csv...\n\n"
        "Join the results of swingopt sweep --shard K/N (from a SLURM job array, GNU\n"
        "parallel, ...) into the CSV a single run of the sweep writes, byte for byte:\n"
        "the common header, every row once, sorted by point index.  The inputs must be\n"
        "of the same sweep (the header's id) and rows found in several inputs must be\n"
        "identical.  Journals (FILE.csv.part) of interrupted shards are accepted too.\n\n"
        "  --out FILE.csv    the merged result (required; written atomically)\n"
        "  --allow-partial   write it even if points are missing (default: error)\n"
        "exit status: 0 merged; 2 bad input (missing points, different sweeps, ...);\n"
        SO_EENV_HELP);
}

int cmd_merge(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, 0, 'o'}, {"allow-partial", no_argument, 0, 'a'},
        {"quiet", no_argument, 0, 'q'},     {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    const char *out = NULL;
    int partial = 0, c;
    cli_seen seen = {0}; /* an option given twice is refused */
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        if (cli_once_getopt(CMD, &seen, opts, NULL, c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'o': out = optarg; break;
        case 'a': partial = 1; break;
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (!out) return cli_usage(CMD, "--out FILE.csv is required");
    if (optind >= argc) return cli_usage(CMD, "no input files");
    for (int i = optind; i < argc; i++)
        if (!strcmp(argv[i], out))
            return cli_usage(CMD, "--out %s is also an input", out);
    so_error err = {0};
    so_outplan *plan = cli_plan_begin();
    int rc = 0;
    for (int i = optind; i < argc; i++) rc = cli_plan_io(plan, rc, 0, argv[i], "the input", &err);
    rc = cli_plan_io(plan, rc, 1, out, "--out", &err);
    if ((rc = cli_plan_check(CMD, &plan, rc, &err))) return rc;
    so_outplan_free(plan);
    rc = so_sweep_merge((const char *const *)(argv + optind), argc - optind, out, partial, &err);
    if (rc) return cli_fail(CMD, &err);
    if (!cli_quiet) printf("wrote %s from %d file%s\n", out, argc - optind, argc - optind == 1 ? "" : "s");
    return SO_OK;
}
