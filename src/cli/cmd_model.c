/* swingopt model: write a leg model scaled to another subject. */
#include "cli.h"
#include "swingopt/osim.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void)
{
    printf("usage: swingopt model [--mass KG] [--height M] [--segments lab|winter] [--out FILE.sd]\n"
           "       swingopt model --osim FILE.osim [--side r|l] --out FILE.sd\n"
           "       swingopt model --print-default\n\n"
           "Write an SD/FAST system description of the four-link leg scaled to a subject.\n"
           "The built-in model (the lab's 75 kg, 1.77 m leg, problems/leg_model.sd) is the\n"
           "source of every number: with no options the file written is the built-in\n"
           "model, mass for mass, length for length.  The file is checked by parsing it\n"
           "back before it is written.\n\n"
           "  --mass KG        body mass (default 75)\n"
           "  --height M       body height (default 1.77)\n"
           "  --segments lab   (default) the lab's leg scaled geometrically: masses with\n"
           "                   M/75, lengths with H/1.77, inertia with (M/75)(H/1.77)^2\n"
           "  --segments winter  femur and tibia from Winter (1990, Table 3.1) fractions\n"
           "                   of mass and height (at 75 kg: femur 7.50 kg, tibia 3.49 kg,\n"
           "                   ankle 0.2469 m below the tibia COM, against the lab's 7.76 kg,\n"
           "                   3.71 kg, 0.243 m); pelvis and foot as for lab\n"
           "  --out FILE.sd    output (default results/leg_model_scaled.sd)\n"
           "  --print-default  print the built-in model (problems/leg_model.sd) and exit\n\n"
           "With --osim, import the leg of an OpenSim 4 model instead (pelvis, femur,\n"
           "tibia and one foot body made of the bodies rigidly attached below the ankle;\n"
           "the knee's moving centre as '#@ translation' annotations; out-of-plane\n"
           "coordinates held at zero; muscles and other forces ignored) and write it,\n"
           "with comments naming the OpenSim bodies, joints and frames it came from.\n"
           "Every command's --model also reads .osim files directly (with --side).\n"
           "  --osim FILE      OpenSim model to import\n"
           "  --side r|l       leg to import (default r)\n");
}

/* Import, write, and read the written file back: it must give the same
 * model (what the test checks in detail). */
static int import_osim(const char *path, char side, const char *out)
{
    so_error err = {0};
    so_model *m = so_model_read_osim(path, side, &err);
    if (!m) return cli_fail("model", &err);
    int rc = so_model_write(m, out, &err);
    if (rc) {
        so_model_free(m);
        return cli_fail("model", &err);
    }
    so_model *back = so_model_read(out, &err);
    if (!back) {
        so_model_free(m);
        fprintf(stderr, "swingopt model: internal error: the written model does not read back\n");
        return cli_fail("model", &err);
    }
    cli_print_lines(stdout, "  ", m->note);
    printf("wrote %s: %d bodies, %d coordinates, leg mass %.6g kg", out, m->nbody, m->ndof,
           m->total_mass);
    for (int b = 0; b < m->nbody; b++) printf("%s %s %.6g kg", b ? "," : " (", m->body[b].name, m->body[b].mass);
    printf(")\n");
    so_model_free(back);
    so_model_free(m);
    return 0;
}

int cmd_model(int argc, char **argv)
{
    static const struct option opts[] = {
        {"mass", required_argument, 0, 'm'}, {"height", required_argument, 0, 'H'},
        {"out", required_argument, 0, 'o'},  {"print-default", no_argument, 0, 'p'},
        {"osim", required_argument, 0, 'O'}, {"side", required_argument, 0, 'S'},
        {"segments", required_argument, 0, 'g'},
        {"help", no_argument, 0, 'h'},       {0, 0, 0, 0}};
    const char *osim = NULL;
    char side = 'r';
    double mass = 75.0, height = 1.77;
    so_segments segments = SO_SEGMENTS_LAB;
    const char *out = "results/leg_model_scaled.sd";
    int c, rc;
    cli_seen seen = {0}; /* an option given twice is refused */
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (cli_once_getopt("model", &seen, opts, NULL, c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'm': if ((rc = cli_parse_double("model", "--mass", optarg, &mass))) return rc; break;
        case 'H': if ((rc = cli_parse_double("model", "--height", optarg, &height))) return rc; break;
        case 'o': out = optarg; break;
        case 'g':
            if (so_segments_parse(optarg, &segments))
                return cli_usage("model", "--segments must be lab or winter, not '%s'", optarg);
            break;
        case 'p': fputs(so_model_default_text(), stdout); return 0;
        case 'O': osim = optarg; break;
        case 'S':
            if (strcmp(optarg, "r") && strcmp(optarg, "l"))
                return cli_usage("model", "--side must be r or l, not '%s'", optarg);
            side = optarg[0];
            break;
        case 'h': help(); return 0;
        default: return cli_usage("model", "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) return cli_usage("model", "unexpected argument '%s'", argv[optind]);
    so_error err = {0};
    so_outplan *plan = cli_plan_begin();
    rc = cli_plan_io(plan, 0, 0, osim, "--osim", &err);
    rc = cli_plan_io(plan, rc, 1, out, "--out", &err);
    if ((rc = cli_plan_check("model", &plan, rc, &err))) return rc;
    so_outplan_free(plan);
    if (osim) return import_osim(osim, side, out);
    char *text = so_model_scaled_text_segments(mass, height, segments, &err);
    if (!text) return cli_fail("model", &err);
    so_model *m = so_model_parse(text, out, &err);
    if (!m) {
        free(text);
        return cli_fail("model", &err);
    }
    so_outfile of;
    rc = so_file_open(&of, out, &err);
    if (!rc) {
        fputs(text, of.fp);
        rc = so_file_commit(&of, &err);
    }
    free(text);
    if (rc) {
        so_model_free(m);
        return cli_fail("model", &err);
    }
    printf("wrote %s: %d bodies, %d coordinates, total mass %.2f kg (femur %.3f kg, tibia %.3f kg)\n",
           out, m->nbody, m->ndof, m->total_mass, m->body[1].mass, m->body[2].mass);
    so_model_free(m);
    return 0;
}
