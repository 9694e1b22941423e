// Analytic calibration-target frames for tests and benchmarks (no renderer): each pixel's ray is
// intersected with a sphere and the room (floor z = 0, optional walls) in closed form, optionally
// with Kinect-like noise in the disparity domain (eq. 1: Gaussian disparity noise such that sigma_z
// ≈ coeff · z², then quantisation to whole raw disparity units), optionally lateral noise (the
// reading of pixel u is the depth seen along a ray shifted by a Gaussian sub-pixel offset), and the
// depth rounded to mm.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"
#include "core/rng.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief What the synthetic depth camera sees and how noisy it is.
struct SyntheticSceneOptions {
  double sphere_radius_m = 0.15;  // the target's radius
  bool walls = true;              // a square room around the origin, besides the floor
  double room_half_size_m = 4.0;  // walls at x, y = ±this
  bool noise = false;             // Kinect-like disparity noise and quantisation
  double noise_coeff = 1.425e-3;  // sigma_z = coeff · z² (1/m)
  double disparity_step = 1.0;    // quantisation of the raw disparity (units of eq. 1's d)
  double lateral_sigma_px = 0.0;  // with noise: each reading's ray is shifted by N(0, this) px
  double min_depth_m = 0.5;       // no reading nearer (0)
  double max_depth_m = 8.0;       // no reading farther (0)
};

/// \brief A platform of Kinects on a ring looking at its centre, and sphere positions all of them
/// see.
struct SyntheticRig {
  Calibration truth;
  std::vector<Eigen::Vector3d> sphere_centres_in_world;
};

/// \brief world_from_kinect of a Kinect at `position` looking at `target` (camera x right, y down,
/// z forward; no roll: x is horizontal).
Rigid3 LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

/// \brief `kinect_count` Kinects (640×480, fx = fy = 580) at `ring_radius_m` from the origin, 1.8 m
/// high, looking at (0, 0, 0.9); `positions` sphere centres drawn (seeded) inside the volume every
/// Kinect sees whole.
SyntheticRig MakeRingRig(int kinect_count, int positions, double ring_radius_m,
                         double sphere_radius_m, uint64_t seed);

/// \brief The depth image (mm, 0 = no reading) of the scene with the sphere at `sphere_in_world`.
/// \param[in] rng used only with options.noise
std::vector<uint16_t> RenderTargetDepth(const Intrinsics& intrinsics,
                                        const Rigid3& world_from_kinect,
                                        const Eigen::Vector3d* sphere_in_world,
                                        const SyntheticSceneOptions& options, Rng* rng);

/// \brief Every Kinect's pose moved by a rotation of exactly rotation_deg about a random axis and a
/// translation of exactly translation_m in a random direction (seeded), as the simulator perturbs.
Calibration PerturbCalibration(const Calibration& calibration, double rotation_deg,
                               double translation_m, uint64_t seed);

}  // namespace cylhon
