// PlaneInlierCounter against the count it replaces, pcl::SampleConsensusModelPlane's
// countWithinDistance (FitPlane's RANSAC keeps the same planes only if every count is the same).
#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <cmath>
#include <random>

#include "cpc/plane_inliers.h"

namespace cylhon {
namespace {

TEST(PlaneInlierCounter, CountsAsPclDoesEvenAtTheThreshold) {
  // Points placed at the threshold's distance from random planes, give or take a few float steps,
  // so that the order of the float operations and the comparison decide many of them; plus points
  // spread in a room. Sizes that are not multiples of 4 exercise the scalar tail.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> steps(-6, 6);
  int boundary_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Every 10th plane is z = 0, whose distances are |z| exactly: points at the float nearest to
    // the threshold test the comparison (that float may lie above or below the threshold).
    const bool horizontal = trial % 10 == 0;
    const Eigen::Vector3f normal = horizontal ? Eigen::Vector3f::UnitZ()
                                              : Eigen::Vector3f(unit(rng), unit(rng), unit(rng)).normalized();
    const float d = horizontal ? 0.0f : 2.0f * unit(rng);
    const double threshold = horizontal || trial % 3 == 2 ? 0.0125 + 0.001 * unit(rng)
                                                          : (trial % 3 == 0 ? 0.03 : 0.02);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    const int count = 997 + trial;
    for (int i = 0; i < count; ++i) {
      Eigen::Vector3f p(3 * unit(rng), 3 * unit(rng), 1.5f + 1.5f * unit(rng));
      if (i % 2 == 0) {  // onto the plane, then out to ±threshold and a few float steps beyond
        p -= (normal.dot(p) + d) * normal;
        float offset = static_cast<float>(threshold);
        for (int s = steps(rng); s != 0; s += s > 0 ? -1 : 1)
          offset = std::nextafter(offset, s > 0 ? 1.0f : 0.0f);
        p += (i % 4 == 0 ? offset : -offset) * normal;
      }
      cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
    const pcl::SampleConsensusModelPlane<pcl::PointXYZ> model(cloud);
    Eigen::VectorXf plane(4);
    plane << normal.x(), normal.y(), normal.z(), d;
    const PlaneInlierCounter counter(&(*cloud)[0].x, cloud->size(), 4);
    const size_t expected = model.countWithinDistance(plane, threshold);
    EXPECT_EQ(counter.Count(plane.data(), threshold), expected) << "trial " << trial;
    // How many points lie so near the threshold that one float step decides them: the test's
    // subject (an exact-arithmetic count would get them wrong).
    for (const auto& q : *cloud) {
      const float distance =
          std::abs((plane[0] * q.x + plane[2] * q.z) + (plane[1] * q.y + plane[3]));
      if (std::abs(distance - static_cast<float>(threshold)) <= 4e-8f) ++boundary_cases;
    }
  }
  EXPECT_GT(boundary_cases, 10000);
}

TEST(PlaneInlierCounter, AnEmptyCloudHasNoInliers) {
  const float plane[4] = {0, 0, 1, 0};
  EXPECT_EQ(PlaneInlierCounter(nullptr, 0, 4).Count(plane, 0.03), 0u);
}

}  // namespace
}  // namespace cylhon
