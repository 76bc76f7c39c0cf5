/* The SD/FAST joint types swingopt supports: names, axis counts and how
 * each expands into single-axis links.  One table for the .sd parser, the
 * builder and the writer. */
#ifndef SWINGOPT_MODEL_JOINT_H
#define SWINGOPT_MODEL_JOINT_H

#include "swingopt/model.h"

/* The supported type names, for messages. */
#define SO_JOINT_SUPPORTED_NAMES "weld, pin, slider, planar, cylinder, ujoint, gimbal, bushing"

/* Number of "pin =" lines (axes) the .sd file gives, or -1. */
int so_joint_naxes(so_joint_type t);
/* Number of coordinates (a cylinder has one axis but two coordinates). */
int so_joint_ndof(so_joint_type t);
/* The .sd name ("pin", ...), "?" for no type. */
const char *so_joint_name(so_joint_type t);
/* The type named name (lower case), or SO_JOINT_NTYPES. */
so_joint_type so_joint_from_name(const char *name);
/* 1 if name (lower case) is an SD/FAST joint type swingopt does not
 * support (ball, free, bearing, the reversed r* types). */
int so_joint_unsupported(const char *name);
/* The single-axis links of a body's joint: kind (so_axis_kind) and unit
 * axis of each; returns their number (so_joint_ndof). */
int so_joint_links(const so_body *b, int kinds[6], double axes[6][3]);

#endif
