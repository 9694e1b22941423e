// Stacked-fragment merging (see stages.h: MergeStackedClusters).
#include <algorithm>
#include <limits>
#include <numeric>

#include "core/log.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

/// True when one footprint circle lies inside the other's (+ margin) and their z ranges overlap by at
/// most `max_z_overlap` of the lower cluster's height: one sits above the other.
bool Stacked(const Footprint& a, const Footprint& b, const ReconstructOptions& options) {
  const double distance_m = (a.centroid - b.centroid).norm();
  const double inner_m = std::min(a.radius_m, b.radius_m), outer_m = std::max(a.radius_m, b.radius_m);
  if (distance_m + inner_m > outer_m + options.merge_margin_m) return false;
  const double overlap_m = std::min(a.z_max, b.z_max) - std::max(a.z_min, b.z_min);
  if (overlap_m <= 0) return true;
  // Thin fragments (a pole piece, a seat) have no height to speak of: measure against a voxel.
  const double smaller_height_m =
      std::max(std::min(a.z_max - a.z_min, b.z_max - b.z_min), options.cluster_tolerance_m);
  return overlap_m <= options.merge_max_z_overlap * smaller_height_m;
}

}  // namespace

Footprint FootprintOf(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices) {
  Footprint footprint;
  for (int i : indices) {
    footprint.centroid += points[i].head<2>().cast<double>();
    footprint.z_min = std::min(footprint.z_min, static_cast<double>(points[i].z()));
    footprint.z_max = std::max(footprint.z_max, static_cast<double>(points[i].z()));
  }
  footprint.centroid /= static_cast<double>(indices.size());
  for (int i : indices) {
    footprint.radius_m =
        std::max(footprint.radius_m, (points[i].head<2>().cast<double>() - footprint.centroid).norm());
  }
  return footprint;
}

std::vector<std::vector<int>> MergeStackedClusters(const std::vector<Eigen::Vector3f>& points,
                                                   std::vector<std::vector<int>> clusters,
                                                   const ReconstructOptions& options) {
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [](const std::vector<int>& c) { return c.empty(); }),
                 clusters.end());
  // Largest first. One pass over the footprints as clustered: each cluster joins the largest cluster
  // it is stacked with (whose footprint then contains its own, so joins nest and never chain outwards
  // — footprints are not recomputed after a join, or a body would creep across its neighbours).
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<Footprint> footprints;
  footprints.reserve(clusters.size());
  for (const auto& cluster : clusters) footprints.push_back(FootprintOf(points, cluster));
  std::vector<size_t> root(clusters.size());
  std::iota(root.begin(), root.end(), size_t{0});
  for (size_t fragment = 1; fragment < clusters.size(); ++fragment) {
    for (size_t body = 0; body < fragment; ++body) {
      if (!Stacked(footprints[body], footprints[fragment], options)) continue;
      root[fragment] = root[body];  // bodies are visited before their fragments: roots are final
      if (clusters[fragment].size() >= 10) {  // single stray points are not worth a line
        spdlog::debug("cluster of {} points (z {:.2f}..{:.2f} m) merged into one of {} (z {:.2f}..{:.2f} m)",
                      clusters[fragment].size(), footprints[fragment].z_min, footprints[fragment].z_max,
                      clusters[body].size(), footprints[body].z_min, footprints[body].z_max);
      }
      break;
    }
  }
  for (size_t fragment = clusters.size(); fragment-- > 0;) {
    if (root[fragment] == fragment) continue;
    auto& body = clusters[root[fragment]];
    body.insert(body.end(), clusters[fragment].begin(), clusters[fragment].end());
    clusters[fragment].clear();
  }
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [](const std::vector<int>& c) { return c.empty(); }),
                 clusters.end());
  for (auto& cluster : clusters) std::sort(cluster.begin(), cluster.end());
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace cylhon
