// The pose generator: the families of poses a room sees, each from a few parameters,
// with joint angles kept inside anatomical limits. Poses are built in MakeHuman's rest world axes
// (left +X, up +Y, front +Z): hip and knee flexion and trunk bending turn about X, abduction and
// lateral bending about Z, head yaw about Y; limbs that must point somewhere (an arm up to a shelf,
// a hand to the ear) are aimed by the minimal rotation of the bone's rest direction. Grounding
// (feet on z = 0) is done by the caller on the skinned mesh; a seated pose chooses its hip flexion
// so that the seat contact lies `seat_height_m` above the soles.
#pragma once

#include "body/body.h"
#include "body/body_impl.h"
#include "body/rig.h"

namespace cylhon::body {

/// \brief The rotations of a generated family (spec.family must not be kRest or kBvh).
Pose GeneratePose(const PoseSpec& spec, const Rig& rig, const RestBody& rest);

/// \brief Lowest y (dm, MakeHuman frame) of the skinned vertices whose strongest bone is one of
/// `bones`, over the body and every worn garment; +inf when there are none.
double LowestY(const Rig& rig, const RestBody& rest, const Pose& pose,
               const std::vector<int>& bones, bool garments_too);

}  // namespace cylhon::body
