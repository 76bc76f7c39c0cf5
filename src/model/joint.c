/* The joint table (see joint.h). */
#include "model/joint.h"

#include <string.h>

enum { R = SO_AXIS_ROT, P = SO_AXIS_TRANS };

static const struct {
    const char *name;
    so_joint_type type;
    int naxes, ndof;
    int kind[6]; /* so_axis_kind of each link */
    int axis[6]; /* which "pin =" axis each link moves along or about */
} joints[] = {
    {"weld", SO_JOINT_WELD, 0, 0, {0}, {0}},
    {"pin", SO_JOINT_PIN, 1, 1, {R}, {0}},
    {"slider", SO_JOINT_SLIDER, 1, 1, {P}, {0}},
    {"planar", SO_JOINT_PLANAR, 3, 3, {P, P, R}, {0, 1, 2}},
    {"cylinder", SO_JOINT_CYLINDER, 1, 2, {P, R}, {0, 0}},
    {"ujoint", SO_JOINT_UJOINT, 2, 2, {R, R}, {0, 1}},
    {"gimbal", SO_JOINT_GIMBAL, 3, 3, {R, R, R}, {0, 1, 2}},
    {"bushing", SO_JOINT_BUSHING, 6, 6, {P, P, P, R, R, R}, {0, 1, 2, 3, 4, 5}},
};
enum { NJOINTS = sizeof joints / sizeof joints[0] };

static int row(so_joint_type t)
{
    for (int i = 0; i < NJOINTS; i++)
        if (joints[i].type == t) return i;
    return -1;
}

int so_joint_naxes(so_joint_type t)
{
    int i = row(t);
    return i < 0 ? -1 : joints[i].naxes;
}

int so_joint_ndof(so_joint_type t)
{
    int i = row(t);
    return i < 0 ? -1 : joints[i].ndof;
}

const char *so_joint_name(so_joint_type t)
{
    int i = row(t);
    return i < 0 ? "?" : joints[i].name;
}

so_joint_type so_joint_from_name(const char *name)
{
    for (int i = 0; i < NJOINTS; i++)
        if (!strcmp(name, joints[i].name)) return joints[i].type;
    return SO_JOINT_NTYPES;
}

int so_joint_unsupported(const char *name)
{
    static const char *const known[] = {
        "ball", "free", "bearing", "rpin", "rslider", "rplanar", "rcylinder", "rujoint",
        "rgimbal", "rbushing", "rbearing", "rball", "rfree", "rweld"};
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (!strcmp(name, known[i])) return 1;
    return 0;
}

int so_joint_links(const so_body *b, int kinds[6], double axes[6][3])
{
    int i = row(b->joint);
    if (i < 0) return -1;
    for (int k = 0; k < joints[i].ndof; k++) {
        kinds[k] = joints[i].kind[k];
        memcpy(axes[k], b->axis[joints[i].axis[k]], sizeof axes[k]);
    }
    return joints[i].ndof;
}
