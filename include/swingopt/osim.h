/* swingopt: import of OpenSim 4 models (.osim XML) as the planar leg.
 *
 * The leg of one side is taken from the model: the pelvis (root; the
 * ground-pelvis joint's sagittal rotation and the two translations in the
 * xy plane become a planar joint), the femur (hip flexion), the tibia (knee
 * angle; a CustomJoint's translation functions of the knee angle become a
 * moving joint centre, so_moving) and one foot body made of the ankle's
 * child and every body rigidly attached below it (talus, calcaneus, toes:
 * masses, centres of mass and inertias combined by the parallel-axis
 * theorem).  The leg is found by OpenSim's gait-model coordinate names:
 * hip_flexion_<side>, knee_angle_<side>, ankle_angle_<side>; coordinates
 * keep their OpenSim names and carry roles (so_role).
 *
 * Joint frames come from the joints' PhysicalOffsetFrames (translation,
 * and orientation as body-fixed x-y-z Euler angles).  Every coordinate of
 * the leg that is not one of the four sagittal ones (hip adduction and
 * rotation, subtalar, mtp, pelvis list/rotation/tz, ...) is held at zero;
 * a rotation axis off the z axis by less than 45 degrees is projected onto
 * it (the child's orientation at zero angle kept), more is refused.  What
 * was held, projected and ignored (muscles and other forces, the other
 * leg, the torso) is stated in m->note and in the bodies' notes.
 * Constraints on the leg and closed loops are refused by name with
 * file:line (SO_EINPUT). */
#ifndef SWINGOPT_OSIM_H
#define SWINGOPT_OSIM_H

#include "swingopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* side: 'r' or 'l' (0 = 'r'). */
so_model *so_model_read_osim(const char *path, char side, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
