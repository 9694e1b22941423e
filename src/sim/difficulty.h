// What makes a capture hard (labels.csv): how much of the subject the Kinects see and how
// near the nearest other object is. Both are measured on the planned scene, before any recording is
// written, so every shard writes the same labels.csv:
//   visible_fraction = Σ_kinects pixels showing the subject in the scene
//                      / Σ_kinects pixels showing it with the room alone (occlusion by furniture,
//                      other objects and the subject's own props), from noise-free ray casts at a
//                      reduced resolution (every `stride`-th pixel);
//   nearest_object_m = the smallest distance between the subject's surface and any clutter object's
//                      surface (exact below 0.5 m, where it decides the hard set; above it, at
//                      least the distance found, from footprints when no surface lies within 1 m).
#pragma once

#include <vector>

#include "sim/kinect_renderer.h"
#include "sim/scene.h"

namespace cylhon {

struct FrameDifficulty {
  double visible_fraction = 1.0;
  double nearest_object_m = 0.0;  // +inf without clutter
};

/// \brief Difficulty of one frame: `scene` is room (0), subject (scene.subject_mesh), clutter, and
/// the subject's props (meshes listed in `props`, never clutter).
FrameDifficulty MeasureDifficulty(const Scene& scene, const std::vector<int>& props,
                                  const std::vector<KinectPose>& kinects, int stride);

}  // namespace cylhon
