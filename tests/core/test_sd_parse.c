/* The .sd parser: round trip and the errors a user meets. */
#include "swingopt/model.h"
#include "../tap.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const char *base =
    "gravity = 0 -9.81 0\n"
    "body = a inb = ground joint = pin\n"
    "mass = 1\ninertia = 1 1 1\nbodytojoint = 0 1 0\ninbtojoint = 0 0 0\npin = 0 0 1\n";

/* text must fail with a message that contains want (file:line: problem) */
static void bad(const char *text, const char *want, const char *what)
{
    so_error err = {0};
    so_model *m = so_model_parse(text, "bad.sd", &err);
    tap_ok(!m && err.code == SO_EINPUT && strstr(err.msg, want) != NULL,
           "%s: \"%s\" (want \"%s\")", what, err.msg, want);
    so_model_free(m);
}

int main(void)
{
    char buf[4096];
    bad("", "bad.sd:1: no bodies", "empty file");
    bad("gravity = 0 -9.81\n", "bad.sd:1: gravity needs 3 numbers, found 2", "short gravity");
    snprintf(buf, sizeof buf, "%smasss = 2\n", base);
    bad(buf, "bad.sd:8: unknown keyword 'masss'", "misspelt keyword");
    bad("body = a inb = femur joint = pin\nmass = 1\n", "bad.sd:1: unknown inboard body 'femur'",
        "unknown inboard");
    bad("body = a inb = a joint = pin\n", "bad.sd:1: body 'a' cannot be its own inboard", "self inboard");
    bad("body = a inb = ground joint = hinge\n", "bad.sd:1: unknown joint type 'hinge'", "unknown joint");
    bad("body = a inb = ground joint = ball\n", "bad.sd:1: joint type 'ball' is valid SD/FAST but not supported",
        "unsupported joint");
    snprintf(buf, sizeof buf, "%spin = 1 0 0\n", base);
    bad(buf, "bad.sd:2: wrong axis count: a pin joint needs 1 'pin =' line, body 'a' has 2", "axis count");
    bad("body = a inb = ground joint = planar\nmass = 1\ninertia = 1 1 1\npin = 1 0 0\n",
        "bad.sd:1: wrong axis count: a planar joint needs 3", "planar axis count");
    bad("body = a inb = ground joint = pin\nmass = -2\n", "bad.sd:2: mass of body 'a' must be positive",
        "negative mass");
    bad("body = a inb = ground joint = pin\nmass = 0\n", "bad.sd:2: mass of body 'a' must be positive", "zero mass");
    bad("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 0 0\n 0 -1 0\n 0 0 1\n",
        "bad.sd:3: inertia of body 'a' is not positive definite", "indefinite inertia");
    bad("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 2 0\n 0 1 0\n 0 0 1\n",
        "bad.sd:3: inertia of body 'a' is not symmetric", "asymmetric inertia");
    bad("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 1\n", "bad.sd:3: inertia needs 3",
        "inertia count");
    bad("body = a inb = ground joint = pin\nmass = 1 kg\n", "bad.sd:2: mass: 'kg' is not a finite number",
        "units in a number");
    bad("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 1 1\npin = 0 0 0\n",
        "bad.sd:4: pin axis is the zero vector", "zero axis");
    snprintf(buf, sizeof buf, "%sbody = a inb = ground joint = pin\n", base);
    bad(buf, "bad.sd:8: body 'a' defined twice (first at line 2)", "duplicate body");
    bad("body = a inb = ground joint = pin\ninertia = 1 1 1\npin = 0 0 1\n", "bad.sd:1: body 'a' has no 'mass ='",
        "missing mass");
    bad("mass = 3\n", "bad.sd:1: 'mass' before any 'body ='", "mass before body");
    bad("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 1 1\npin = 0 0 1\nprescribed = 1 1\n",
        "bad.sd:5: prescribed: body 'a' has 1 coordinates, 2 values given", "prescribed count");
    bad("body = a inb = ground joint = pin\nmass = 1 \x01\n", "bad.sd:2: unexpected character", "binary garbage");

    /* round trip: write the default model, read it back, same numbers */
    so_error err = {0};
    so_model *m = so_model_default(&err);
    char path[] = "/tmp/so_sd_rtXXXXXX";
    int fd = mkstemp(path);
    if (fd >= 0) close(fd);
    int rc = so_model_write(m, path, &err);
    so_model *m2 = rc ? NULL : so_model_read(path, &err);
    int same = m2 && m2->ndof == m->ndof && m2->nbody == m->nbody;
    double emax = 0;
    for (int i = 0; same && i < m->ndof; i++) {
        same = same && !strcmp(m->dof_name[i], m2->dof_name[i]) &&
               m->dof_prescribed[i] == m2->dof_prescribed[i] && m->dof_kind[i] == m2->dof_kind[i];
        emax = fmax(emax, fabs(m->link_mass[i] - m2->link_mass[i]));
        for (int k = 0; k < 3; k++) {
            emax = fmax(emax, fabs(m->dof_offset[i][k] - m2->dof_offset[i][k]));
            emax = fmax(emax, fabs(m->link_com[i][k] - m2->link_com[i][k]));
        }
        for (int k = 0; k < 9; k++) emax = fmax(emax, fabs(m->link_icom[i][k] - m2->link_icom[i][k]));
    }
    tap_ok(same && emax < 1e-12, "write/read round trip of the default model (max diff %.3g)", emax);
    tap_ok(m->dof_prescribed[0] == SO_PRES_SWITCH && m->dof_prescribed[5] == SO_PRES_SWITCH,
           "prescribed = ? flags parsed");
    remove(path);

    /* issue 14 item 6: the default subject of the scaling (75 kg, 1.77 m,
     * lab segments) is the built-in model, number for number (exact: the
     * numbers are the built-in model's times 1, printed with %.10g, so
     * the other subjects below agree to 1e-10, ten digits of numbers < 1) */
    char *txt = so_model_scaled_text(75, 1.77, &err);
    so_model *ms = txt ? so_model_parse(txt, "scaled.sd", &err) : NULL;
    tap_ok(ms != NULL, "scaled model parses (%s)", ms ? "ok" : err.msg);
    if (ms) {
        int nsame = 0, nnum = 0;
        for (int b = 0; b < m->nbody && b < ms->nbody; b++) {
            nnum += 1 + 9 + 3 + 3;
            nsame += ms->body[b].mass == m->body[b].mass;
            for (int k = 0; k < 9; k++) nsame += ms->body[b].inertia[k] == m->body[b].inertia[k];
            for (int k = 0; k < 3; k++) nsame += ms->body[b].btj[k] == m->body[b].btj[k];
            for (int k = 0; k < 3; k++) nsame += ms->body[b].itj[k] == m->body[b].itj[k];
        }
        tap_ok(ms->nbody == m->nbody && nsame == nnum && nnum == 64,
               "75 kg, 1.77 m, lab segments = the built-in model: %d of %d masses, inertias, "
               "joint points equal", nsame, nnum);
        TAP_NEAR(ms->body[1].mass, 7.76, 0, "femur 7.76 kg (the lab's)");
        TAP_NEAR(ms->body[2].mass, 3.71, 0, "tibia 3.71 kg (the lab's)");
        TAP_NEAR(ms->body[3].itj[1], -0.243, 0, "ankle 0.243 m below the tibia COM (the lab's)");
    }
    free(txt);
    so_model_free(ms);
    /* lab segments scale geometrically: 80 kg, 1.85 m */
    txt = so_model_scaled_text(80, 1.85, &err);
    ms = txt ? so_model_parse(txt, "scaled.sd", &err) : NULL;
    if (ms) {
        TAP_NEAR(ms->body[1].mass, 7.76 * 80 / 75, 1e-9, "lab femur mass x 80/75");
        TAP_NEAR(ms->body[2].inertia[8], 0.06415 * 80 / 75 * pow(1.85 / 1.77, 2), 1e-10,
                 "lab tibia Iz x (80/75)(1.85/1.77)^2");
        TAP_NEAR(ms->body[3].itj[1], -0.243 * 1.85 / 1.77, 1e-10, "lab ankle x 1.85/1.77");
    } else tap_ok(0, "scaled 80 kg model: %s", err.msg);
    free(txt);
    so_model_free(ms);
    /* Winter's segments at 75 kg / 1.77 m give Winter's masses */
    txt = so_model_scaled_text_segments(75, 1.77, SO_SEGMENTS_WINTER, &err);
    ms = txt ? so_model_parse(txt, "scaled.sd", &err) : NULL;
    tap_ok(ms != NULL, "Winter-scaled model parses (%s)", ms ? "ok" : err.msg);
    if (ms) {
        TAP_NEAR(ms->body[1].mass, 7.5, 1e-9, "scaled femur mass = 0.100 x 75 kg");
        TAP_NEAR(ms->body[2].mass, 3.4875, 1e-9, "scaled tibia mass = 0.0465 x 75 kg");
        TAP_NEAR(ms->body[1].inertia[8], 7.5 * pow(0.323 * 0.245 * 1.77, 2), 1e-10, "scaled femur Iz");
        TAP_NEAR(ms->body[3].itj[1], -0.567 * 0.246 * 1.77, 1e-10, "ankle 0.567 L below the tibia COM");
        TAP_NEAR(ms->body[0].mass, 11.77, 0, "pelvis: the lab's");
    }
    free(txt);
    so_model_free(ms);
    so_segments sg;
    tap_ok(so_segments_parse("winter", &sg) == 0 && sg == SO_SEGMENTS_WINTER &&
               so_segments_parse("dempster", &sg) == -1,
           "segment table names: lab, winter; others refused");
    txt = so_model_scaled_text(90, 1.9, &err);
    ms = txt ? so_model_parse(txt, "scaled.sd", &err) : NULL;
    if (ms) TAP_NEAR(ms->body[0].mass, 11.77 * 90 / 75, 1e-4, "scaled pelvis mass 90 kg");
    else tap_ok(0, "scaled 90 kg model: %s", err.msg);
    free(txt);
    so_model_free(ms);
    tap_ok(so_model_scaled_text(5, 1.7, &err) == NULL && strstr(err.msg, "--mass"), "absurd mass rejected: %s", err.msg);
    so_model_free(m2);
    so_model_free(m);
    return tap_done();
}
