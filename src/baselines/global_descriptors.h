// PCL's global descriptors as baselines (paper §3.3 comparison, Table 2 rows ESF and VFH): one
// fixed-length vector per candidate cloud, laid out as a DescriptorSet so the same SVM protocol
// (classify/training.h, experiments/pipeline.h) applies. PCL stays in global_descriptors.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/stores.h"

namespace cylhon {

enum class GlobalDescriptorKind {
  kEsf,  // Ensemble of Shape Functions (Wohlkinger & Vincze 2011): 640 bins, no normals
  kVfh,  // Viewpoint Feature Histogram (Rusu et al. 2010): 308 bins, uses the normals
};

/// \brief "ESF" / "VFH".
std::string GlobalDescriptorName(GlobalDescriptorKind kind);
/// \brief 640 (ESF) / 308 (VFH).
int GlobalDescriptorDimension(GlobalDescriptorKind kind);

/// \brief The descriptor of one cloud (world frame, normals as stored). ESF samples point triples
/// at random: the draws come from `seed` (set per candidate, so a candidate's vector does not
/// depend on the others). VFH's viewpoint is `viewpoint_in_world`. Throws cylhon::Error for an
/// empty cloud.
std::vector<float> GlobalDescriptor(
    const Candidate& candidate, GlobalDescriptorKind kind, uint64_t seed,
    const Eigen::Vector3f& viewpoint_in_world = Eigen::Vector3f(0, 0, 2));

/// \brief One row per CPC candidate (view −1) of `set`, plus, for each human, a second identical
/// row with true_front = 1 (the descriptor has no orientation: the protocol's training rows are the
/// humans' true-front rows and the objects' rows; scoring uses the true_front = 0 rows).
/// hypothesis_deg is 0; VFH values are scaled by 1/100 (PCL's sub-histograms sum to 100). Seeds:
/// SeedFor(seed, sample_id + "#" + candidate index).
DescriptorSet DescribeGlobal(const CandidateSet& set, GlobalDescriptorKind kind, uint64_t seed);

}  // namespace cylhon
