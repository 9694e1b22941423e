// The skeleton and its skinning (docs/MAKEHUMAN.md §4–6), in MakeHuman's frame (dm, +Y up, facing
// +Z, left +X). A pose is one rotation per bone in REST WORLD AXES about the bone's head, plus a
// root translation; bone b then moves points by
//   S_root = T(h_root + t)·R_root·T(−h_root),   S_b = S_parent·T(h_b)·R_b·T(−h_b),
// which is how MakeHuman applies a BVH whose rest frames are world-aligned (the bone roll cancels),
// and lets a generated pose say "rotate the knee about the body's left axis" directly. Linear blend
// skinning: v' = Σ_i w_i·S_{b_i}·v over a vertex's (at most 6, normalised) influences.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "body/mh_files.h"

namespace cylhon::body {

/// \brief Up to 6 (bone, weight) influences of one vertex, weights summing to 1 (unused: weight 0).
struct Influences {
  std::array<int, 6> bone{{0, 0, 0, 0, 0, 0}};
  std::array<float, 6> weight{{0, 0, 0, 0, 0, 0}};
};

/// \brief Full normalised weights of one vertex (for deriving garment weights).
using WeightList = std::vector<std::pair<int, float>>;

/// \brief Keeps the 6 largest weights of `weights` (renormalising when there were more), dropping
/// weights <= 1e-4 first; an empty list becomes the root bone at 1.
Influences TopSix(WeightList weights);

class Rig {
 public:
  Rig(SkeletonFile skeleton, const WeightsFile& weights, int vertex_count);

  int bone_count() const { return static_cast<int>(names_.size()); }
  const std::string& name(int bone) const { return names_[bone]; }
  int parent(int bone) const { return parent_[bone]; }
  /// \brief The bone of this name (exact), or -1.
  int Find(const std::string& name) const;
  /// \brief The bone whose name matches as MakeHuman matches BVH names (case-insensitive, ' ' and
  /// '-' as '_'), or -1.
  int FindLoose(const std::string& name) const;

  /// \brief Per bone: its head and tail joints in a (morphed rest) mesh: means of the joint
  /// vertices.
  void Joints(const std::vector<Eigen::Vector3f>& mesh, std::vector<Eigen::Vector3d>* heads,
              std::vector<Eigen::Vector3d>* tails) const;

  const std::vector<Influences>& influences() const { return influences_; }
  const std::vector<WeightList>& full_weights() const { return full_weights_; }
  /// \brief The per-vertex influences of a garment weights file (.mhw indexed by garment vertex).
  std::vector<Influences> InfluencesOf(const WeightsFile& weights, int vertex_count) const;

 private:
  std::vector<std::string> names_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> head_vertices_, tail_vertices_;
  std::map<std::string, int> index_, loose_index_;
  std::vector<Influences> influences_;
  std::vector<WeightList> full_weights_;
};

/// \brief One rotation per bone (rest world axes, about the bone's head) and a root translation
/// (dm).
struct Pose {
  std::vector<Eigen::Matrix3d> rotation;  // bone_count entries (identity: the rest pose)
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();
  static Pose Rest(int bone_count) {
    Pose pose;
    pose.rotation.assign(bone_count, Eigen::Matrix3d::Identity());
    return pose;
  }
};

/// \brief S_b of every bone (parents first, as the rig orders them).
std::vector<Eigen::Affine3d> BoneTransforms(const Rig& rig,
                                            const std::vector<Eigen::Vector3d>& heads,
                                            const Pose& pose);

/// \brief v'_i = Σ w·S_b·v_i (linear blend skinning). Identity transforms reproduce `rest` exactly.
std::vector<Eigen::Vector3f> Skin(const std::vector<Eigen::Affine3d>& transforms,
                                  const std::vector<Influences>& influences,
                                  const std::vector<Eigen::Vector3f>& rest);

/// \brief A BVH's frame 0 as a pose of `rig` (docs/MAKEHUMAN.md §6: axis detection, Z-up
/// conversion, Rx·Ry·Rz in channel order, OFFSETs ignored, root translation scaled by the leg
/// length).
Pose PoseFromBvh(const Rig& rig, const BvhFile& bvh, const std::vector<Eigen::Vector3d>& heads,
                 const std::vector<Eigen::Vector3d>& tails, const std::string& path);

}  // namespace cylhon::body
