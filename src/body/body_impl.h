// Inside the body model (not for users of body.h; tests and the pose generator use it): the loaded
// data, a subject's rest body, and the steps Build() composes.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "body/body.h"
#include "body/mh_files.h"
#include "body/rig.h"

namespace cylhon::body {

/// \brief A garment or hair style, shape-independent parts precomputed.
struct Cloth {
  std::string folder;  // "male_casualsuit01", "short02", ...
  std::string kind;    // "clothes" or "hair"
  ClothFile file;
  QuadMesh mesh;
  std::vector<Influences> influences;       // derived from the body weights (or the .mhw file)
  Eigen::Vector3f thumb_top, thumb_bottom;  // thumbnail colours: upper and lower half
};

/// \brief A subject's unposed body (MakeHuman frame, dm): morphed mesh, joints, fitted garments and
/// what is hidden.
struct RestBody {
  std::vector<Eigen::Vector3f> vertices;  // every base.obj vertex, helpers included
  std::vector<Eigen::Vector3d> heads, tails;
  struct Worn {
    std::shared_ptr<const Cloth> cloth;
    std::vector<Eigen::Vector3f> vertices;  // fitted on the morphed rest mesh
    std::vector<char> quad_visible;
    Eigen::Vector3f rgb_top, rgb_bottom;
    bool split_colours = false;  // suits: top colour above the hips, bottom colour below
  };
  std::vector<Worn> worn;
  std::vector<char> body_quad_visible;  // per base.obj quad: in group "body" and not hidden
  std::vector<char> body_vertex;  // per base.obj vertex: a corner of a "body" quad (no helper)
};

struct BodyModel::Impl {
  std::string dir;
  QuadMesh base;
  std::unique_ptr<Rig> rig;
  std::vector<char> is_body_quad;  // group "body" (helpers and joint cubes are never rendered)

  /// \brief The morphed rest mesh of a shape (base + weighted targets).
  std::vector<Eigen::Vector3f> Morph(const BodyShape& shape) const;
  /// \brief A garment ("clothes") or hair ("hair") folder, loaded once.
  std::shared_ptr<const Cloth> ClothOf(const std::string& kind, const std::string& folder) const;
  /// \brief p = Σ w_k·B[v_k] + diag(s)·d over the garment's vertices (B: morphed rest mesh).
  static std::vector<Eigen::Vector3f> Fit(const Cloth& cloth,
                                          const std::vector<Eigen::Vector3f>& body);
  /// \brief The rest body of a subject (cached by id).
  std::shared_ptr<const RestBody> RestOf(const Subject& subject) const;
  /// \brief A BVH file's pose, loaded once.
  std::shared_ptr<const BvhFile> BvhOf(const std::string& stem) const;
  /// \brief The pose of a spec on a rest body (BVH or generated), before grounding.
  Pose PoseOf(const PoseSpec& spec, const RestBody& rest) const;

 private:
  std::shared_ptr<const Target> TargetOf(const std::string& file) const;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const Target>> targets_;
  mutable std::map<std::string, std::shared_ptr<const Cloth>> cloths_;
  mutable std::map<std::string, std::shared_ptr<const BvhFile>> bvhs_;
  mutable std::deque<std::pair<std::string, std::shared_ptr<const RestBody>>> rest_cache_;
};

/// \brief MakeHuman frame (dm, +Y up, front +Z, left +X) -> body frame (m, z up, front +x, left
/// +y).
inline Eigen::Vector3f ToBodyFrame(const Eigen::Vector3f& mh) {
  return Eigen::Vector3f(mh.z(), mh.x(), mh.y()) * 0.1f;
}

}  // namespace cylhon::body
