// Stage B of the calibration (optional, [calibrate] stage_b):
// point-to-plane refinement between overlapping views of the scene, after stage A. The scene's
// local planes (scene_alignment.h) of every capture are matched projectively between every ordered
// pair of Kinects under the current poses; the matches' point-to-plane residuals
// (point_to_plane_cost.h, Cauchy loss) join stage A's sphere terms in one Ceres problem; solving
// and re-matching alternate in an outer loop until the poses stop moving. Same parameters and gauge
// as stage A: quaternion (EigenQuaternionManifold) + translation per Kinect, Kinect 1 held constant
// — the sphere terms stay in so that what the scene cannot fix (a floor seen by all alone fixes
// only tilt and height) stays where stage A put it.
//
// Off by default ([calibrate] stage_b = false), because it does not improve the simulated train
// recording: its errors vs ground truth move by ±0.5 mm either way with the number of captures (2
// captures: kinect1_from_kinect2 1.64 → 1.68 mm, kinect1_from_kinect3 0.69 → 0.90 mm; rotations
// 0.021 → 0.022° and 0.013 → 0.008°). Over ten other simulated sessions (seeds 2–11) it lowers the
// mean error from 0.025° / 1.40 mm to 0.018° / 1.25 mm, better for 17 of 20 Kinect pairs. The
// reason: with the Kinects' 4 m range the simulated room's walls are out of reach, so the shared
// surfaces are nearly all floor, which fixes only the relative tilt and height — what the sphere
// centres already fix well. On a scene whose shared surfaces fix all six degrees of freedom (tests:
// a room corner seen by two Kinects) it recovers a 0.5° / 2 cm perturbation to about 0.005° / 0.2
// mm.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calib/calibrate.h"
#include "calib/solver_blocks.h"
#include "core/camera.h"
#include "core/rigid3.h"

namespace cylhon {

/// \brief Refines `world_from_kinect` (stage A's result; Kinect 1 stays) and the positions' world
/// centres on the scene plus stage A's terms. Throws cylhon::Error naming a capture's source when
/// the scene gives no match at all, or when a capture's Kinect count or frame size is wrong; and
/// naming stage_b when there is no capture or fewer than two Kinects.
StageBReport RefineOnScene(const std::vector<SceneCapture>& scene,
                           const std::vector<Intrinsics>& intrinsics,
                           const CalibrateOptions& options,
                           const std::vector<SphereTerm>& sphere_terms,
                           std::vector<Eigen::Vector3d>* centres_in_world,
                           std::vector<Rigid3>* world_from_kinect);

}  // namespace cylhon
