#include "sim/difficulty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/closest_point.h"

namespace cylhon {
namespace {

/// Pixels showing mesh `target` in each (subsampled) Kinect view of `scene`.
int64_t SubjectPixels(const Scene& scene, int target, const std::vector<KinectPose>& kinects) {
  const KinectRenderer renderer(scene);
  KinectOptions truth;  // noise-free geometry: only which mesh each ray hits matters
  truth.projector_shadow = truth.grazing_drop = truth.disparity_noise = truth.quantisation = false;
  truth.lateral_jitter = truth.shading = false;
  truth.interference_probability = 0;
  int64_t pixels = 0;
  for (const KinectPose& kinect : kinects) {
    const KinectView view = renderer.Render(kinect, {}, truth, 0);
    pixels += std::count(view.mesh_index.begin(), view.mesh_index.end(), target);
  }
  return pixels;
}

/// Smallest distance from the subject's vertices to the clutter meshes' triangles, searched in 0.5
/// m cells around each vertex (every triangle within 0.5 m of a vertex is seen).
double NearestObject(const Scene& scene, const std::vector<int>& clutter) {
  constexpr float kCell = 0.5f;
  using Key = std::array<int, 3>;
  auto key = [](const Eigen::Vector3f& p) {
    return Key{static_cast<int>(std::floor(p.x() / kCell)),
               static_cast<int>(std::floor(p.y() / kCell)),
               static_cast<int>(std::floor(p.z() / kCell))};
  };
  std::map<Key, std::vector<std::pair<int, int>>> grid;  // cell -> (mesh, triangle)
  for (int m : clutter) {
    const Mesh& mesh = scene.meshes[m];
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      Eigen::Vector3f low = mesh.vertices[mesh.triangles[t][0]], high = low;
      for (int k = 1; k < 3; ++k)
        low = low.cwiseMin(mesh.vertices[mesh.triangles[t][k]]),
        high = high.cwiseMax(mesh.vertices[mesh.triangles[t][k]]);
      const Key a = key(low), b = key(high);
      for (int x = a[0]; x <= b[0]; ++x)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int z = a[2]; z <= b[2]; ++z) grid[{x, y, z}].emplace_back(m, static_cast<int>(t));
    }
  }
  double nearest = std::numeric_limits<double>::infinity();
  const Mesh& subject = scene.meshes[scene.subject_mesh];
  for (const Eigen::Vector3f& p : subject.vertices) {
    const Key k = key(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (const auto& [m, t] : it->second) {
            const Mesh& mesh = scene.meshes[m];
            const auto& tri = mesh.triangles[t];
            nearest = std::min<double>(nearest, PointTriangleDistance<float>(
                                                    p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                                    mesh.vertices[tri[2]]));
          }
        }
  }
  return nearest;
}

}  // namespace

FrameDifficulty MeasureDifficulty(const Scene& scene, const std::vector<int>& props,
                                  const std::vector<KinectPose>& kinects, int stride) {
  std::vector<KinectPose> coarse = kinects;
  for (KinectPose& kinect : coarse) {
    Intrinsics& K = kinect.intrinsics;
    K.width = std::max(1, K.width / stride), K.height = std::max(1, K.height / stride);
    K.fx /= stride, K.fy /= stride;
    K.cx = (K.cx + 0.5) / stride - 0.5, K.cy = (K.cy + 0.5) / stride - 0.5;
  }
  FrameDifficulty difficulty;
  const int64_t seen = SubjectPixels(scene, scene.subject_mesh, coarse);
  Scene alone;  // the room, the subject and its props
  alone.meshes.push_back(scene.meshes[0]);
  alone.meshes.push_back(scene.meshes[scene.subject_mesh]);
  for (int prop : props) alone.meshes.push_back(scene.meshes[prop]);
  alone.subject_mesh = 1;
  const int64_t whole = SubjectPixels(alone, 1, coarse);
  difficulty.visible_fraction = whole > 0 ? std::min(1.0, static_cast<double>(seen) / whole) : 0.0;
  std::vector<int> clutter;
  for (int m = 0; m < static_cast<int>(scene.meshes.size()); ++m)
    if (m != 0 && m != scene.subject_mesh &&
        std::find(props.begin(), props.end(), m) == props.end())
      clutter.push_back(m);
  difficulty.nearest_object_m =
      clutter.empty() ? std::numeric_limits<double>::infinity() : NearestObject(scene, clutter);
  return difficulty;
}

}  // namespace cylhon
