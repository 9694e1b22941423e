#include "baselines/global_descriptors.h"

#include <pcl/features/vfh.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cstdlib>
#include <limits>
#include <random>

#include "core/error.h"
#include "core/rng.h"

// PCL 1.13's ESF seeds rand() with time(nullptr) on every call, so its output changes from run to
// run. We compile PCL's ESF template once more under another name (SeededESFEstimation, same code)
// with srand/rand redirected to a per-thread generator seeded per candidate (determinism: STYLE.md
// 8). PCL's own ESFEstimation and every other rand() user are untouched.
namespace cylhon_esf {
inline thread_local cylhon::Rng generator;
inline void IgnoreTimeSeed(unsigned) {
}  // ESF's srand(time(nullptr)): the seed is set before instead
inline int Draw() {
  return int(std::uniform_int_distribution<int>(0, std::numeric_limits<int>::max())(generator));
}
}  // namespace cylhon_esf

#define ESFEstimation SeededESFEstimation
#define srand(seed) ::cylhon_esf::IgnoreTimeSeed(seed)
#define rand() ::cylhon_esf::Draw()
#include <pcl/features/esf.h>

#include <pcl/features/impl/esf.hpp>
#undef rand
#undef srand
#undef ESFEstimation

namespace cylhon {

std::string GlobalDescriptorName(GlobalDescriptorKind kind) {
  return kind == GlobalDescriptorKind::kEsf ? "ESF" : "VFH";
}

int GlobalDescriptorDimension(GlobalDescriptorKind kind) {
  return kind == GlobalDescriptorKind::kEsf ? 640 : 308;
}

std::vector<float> GlobalDescriptor(const Candidate& candidate, GlobalDescriptorKind kind,
                                    uint64_t seed, const Eigen::Vector3f& viewpoint_in_world) {
  if (candidate.points_in_world.empty()) {
    throw Error("candidate " + candidate.sample_id + ": empty cloud (no " +
                GlobalDescriptorName(kind) + ")");
  }
  if (kind == GlobalDescriptorKind::kEsf) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->resize(candidate.points_in_world.size());
    for (size_t i = 0; i < cloud->size(); ++i)
      (*cloud)[i].getVector3fMap() = candidate.points_in_world[i];
    cylhon_esf::generator.seed(seed);
    pcl::SeededESFEstimation<pcl::PointXYZ, pcl::ESFSignature640> esf;
    esf.setInputCloud(cloud);
    pcl::PointCloud<pcl::ESFSignature640> out;
    esf.compute(out);
    if (out.size() != 1) throw Error("candidate " + candidate.sample_id + ": ESF failed");
    return std::vector<float>(out[0].histogram, out[0].histogram + 640);
  }
  if (candidate.normals_in_world.size() != candidate.points_in_world.size()) {
    throw Error("candidate " + candidate.sample_id + ": " +
                std::to_string(candidate.normals_in_world.size()) + " normals for " +
                std::to_string(candidate.points_in_world.size()) + " points (VFH needs both)");
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  cloud->resize(candidate.points_in_world.size());
  normals->resize(candidate.points_in_world.size());
  for (size_t i = 0; i < cloud->size(); ++i) {
    (*cloud)[i].getVector3fMap() = candidate.points_in_world[i];
    (*normals)[i].getNormalVector3fMap() = candidate.normals_in_world[i];
  }
  pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud(cloud);
  vfh.setInputNormals(normals);
  vfh.setSearchMethod(
      pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  vfh.setViewPoint(viewpoint_in_world.x(), viewpoint_in_world.y(), viewpoint_in_world.z());
  pcl::PointCloud<pcl::VFHSignature308> out;
  vfh.compute(out);
  if (out.size() != 1) throw Error("candidate " + candidate.sample_id + ": VFH failed");
  return std::vector<float>(out[0].histogram, out[0].histogram + 308);
}

DescriptorSet DescribeGlobal(const CandidateSet& set, GlobalDescriptorKind kind, uint64_t seed) {
  DescriptorSet out;
  out.dimension = GlobalDescriptorDimension(kind);
  out.attributes["descriptor"] = GlobalDescriptorName(kind);
  out.attributes["dimension"] = std::to_string(out.dimension);
  for (size_t index = 0; index < set.candidates.size(); ++index) {
    const Candidate& candidate = set.candidates[index];
    if (candidate.view != -1 || candidate.points_in_world.empty()) continue;
    std::vector<float> values = GlobalDescriptor(
        candidate, kind, SeedFor(seed, candidate.sample_id + "#" + std::to_string(index)));
    // PCL's VFH sub-histograms sum to 100 each: scale to fractions, the range of the other
    // descriptors, so the RBF γ grid of [svm] means the same thing.
    if (kind == GlobalDescriptorKind::kVfh) {
      for (float& value : values) value *= 0.01f;
    }
    const int rows = candidate.label == 1 ? 2 : 1;
    for (int row = 0; row < rows; ++row) {
      out.descriptors.insert(out.descriptors.end(), values.begin(), values.end());
      out.label.push_back(int8_t(candidate.label));
      out.subject.push_back(candidate.subject);
      out.view.push_back(-1);
      out.hypothesis_deg.push_back(0.0f);
      out.true_front.push_back(int8_t(row == 1));
      out.frontal_deg.push_back(candidate.frontal_deg);
      out.sample_id.push_back(candidate.sample_id);
      out.candidate.push_back(int64_t(index));
    }
  }
  return out;
}

}  // namespace cylhon
