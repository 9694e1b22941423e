// A plain, obviously-correct CylHON (paper §2.2, eq. 5–8), point by point and hypothesis by
// hypothesis, with no precomputation. The tests compare the fast CylHon against it; the benchmark
// times it. Do not optimise this file.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "descriptor/descriptor.h"

namespace cylhon {

/// \brief The descriptor of one cloud (world frame) for the hypothesised front `hypothesis_deg`.
std::vector<float> ReferenceDescriptor(const DescriptorOptions& options,
                                       const std::vector<Eigen::Vector3f>& points_in_world,
                                       const std::vector<Eigen::Vector3f>& normals_in_world,
                                       double hypothesis_deg);

}  // namespace cylhon
