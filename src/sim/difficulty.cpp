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

/// Distance from `p` to the box [low, high] (0 inside): a lower bound of its distance to anything
/// inside the box.
float BoxDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& low, const Eigen::Vector3f& high) {
  const Eigen::Vector3f gap = (low - p).cwiseMax(p - high).cwiseMax(0.0f);
  return gap.norm();
}

/// Smallest distance from the subject's vertices to the clutter meshes' triangles, searched in 0.5
/// m cells around each vertex (every triangle within 0.5 m of a vertex is seen). A triangle whose
/// bounding box is farther than the nearest distance found so far cannot lower it and is skipped
/// (the slack covers float rounding many times over), and so is a whole cell whose triangles' box is:
/// the result is the exhaustive minimum.
double NearestObject(const Scene& scene, const std::vector<int>& clutter) {
  constexpr float kCell = 0.5f;
  constexpr double kSlack = 1e-5;  // m
  using Key = std::array<int, 3>;
  auto key = [](const Eigen::Vector3f& p) {
    return Key{static_cast<int>(std::floor(p.x() / kCell)),
               static_cast<int>(std::floor(p.y() / kCell)),
               static_cast<int>(std::floor(p.z() / kCell))};
  };
  struct Triangle {
    Eigen::Vector3f low, high;
    const Eigen::Vector3f *a, *b, *c;
  };
  struct Cell {
    Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f high = -low;
    std::vector<int> triangles;  // indices into `triangles`
  };
  std::vector<Triangle> triangles;
  std::map<Key, Cell> grid;
  for (int m : clutter) {
    const Mesh& mesh = scene.meshes[m];
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      Triangle triangle{mesh.vertices[tri[0]], mesh.vertices[tri[0]], &mesh.vertices[tri[0]],
                        &mesh.vertices[tri[1]], &mesh.vertices[tri[2]]};
      for (int k = 1; k < 3; ++k)
        triangle.low = triangle.low.cwiseMin(mesh.vertices[tri[k]]),
        triangle.high = triangle.high.cwiseMax(mesh.vertices[tri[k]]);
      const Key a = key(triangle.low), b = key(triangle.high);
      for (int x = a[0]; x <= b[0]; ++x)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int z = a[2]; z <= b[2]; ++z) {
            Cell& cell = grid[{x, y, z}];
            cell.low = cell.low.cwiseMin(triangle.low);
            cell.high = cell.high.cwiseMax(triangle.high);
            cell.triangles.push_back(static_cast<int>(triangles.size()));
          }
      triangles.push_back(triangle);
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
          const Cell& cell = it->second;
          if (BoxDistance(p, cell.low, cell.high) > nearest + kSlack) continue;
          for (const int t : cell.triangles) {
            const Triangle& triangle = triangles[t];
            if (BoxDistance(p, triangle.low, triangle.high) > nearest + kSlack) continue;
            nearest = std::min<double>(
                nearest, PointTriangleDistance<float>(p, *triangle.a, *triangle.b, *triangle.c));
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
