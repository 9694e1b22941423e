// Numerical guards of the per-view normal estimation: collinear neighbours, too few points
// for the estimator, views too small for integral images. Such points must be dropped and counted in
// `degenerate` (reconstruct logs the total), never kept with a NaN or arbitrary normal.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cpc/stages.h"

namespace cylhon {
namespace {

OrganizedView Line(int width, int height) {
  OrganizedView view;
  view.width = width;
  view.height = height;
  for (int i = 0; i < width * height; ++i)
    view.points_in_camera.emplace_back(0.01f * float(i), 0.02f * float(i), 1.5f);
  return view;
}

void ExpectUnitNormalsTowardsSensor(const OrientedCloud& cloud) {
  ASSERT_EQ(cloud.normals.size(), cloud.points.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_TRUE(cloud.normals[i].allFinite());
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0f, 1e-4f);
    EXPECT_GE(cloud.normals[i].dot(-cloud.points[i]), 0.0f);
  }
}

TEST(NormalGuards, CollinearNeighboursAreDroppedAndCounted) {
  ReconstructOptions options;
  options.normal_method = NormalMethod::kKnnPlaneFit;
  options.normal_k = 8;
  size_t degenerate = 0;
  const OrientedCloud cloud = EstimateViewNormals(Line(30, 1), 0, options, &degenerate);
  // Every neighbourhood is exactly collinear: no plane, so no normal.
  EXPECT_EQ(cloud.size(), 0u);
  EXPECT_EQ(degenerate, 30u);
}

TEST(NormalGuards, TooFewPointsForTheEstimatorAreDroppedAndCounted) {
  for (const NormalMethod method :
       {NormalMethod::kKnnPlaneFit, NormalMethod::kIntegralAverageGradient,
        NormalMethod::kIntegralCovariance}) {
    ReconstructOptions options;
    options.normal_method = method;
    OrganizedView view;  // 2x1: fewer than 3 points, and narrower than an integral-image window
    view.width = 2;
    view.height = 1;
    view.points_in_camera = {{0, 0, 1}, {0.01f, 0, 1}};
    size_t degenerate = 0;
    const OrientedCloud cloud = EstimateViewNormals(view, 0, options, &degenerate);
    EXPECT_EQ(cloud.size(), 0u) << int(method);
    EXPECT_EQ(degenerate, 2u) << int(method);
    // An empty view: nothing kept, nothing counted, no crash.
    OrganizedView empty;
    degenerate = 0;
    EXPECT_EQ(EstimateViewNormals(empty, 0, options, &degenerate).size(), 0u);
    EXPECT_EQ(degenerate, 0u);
  }
}

TEST(NormalGuards, AllNanViewKeepsNothing) {
  OrganizedView view;
  view.width = 8;
  view.height = 6;
  view.points_in_camera.assign(48, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  for (const NormalMethod method : {NormalMethod::kKnnPlaneFit, NormalMethod::kIntegralAverageGradient}) {
    ReconstructOptions options;
    options.normal_method = method;
    size_t degenerate = 0;
    EXPECT_EQ(EstimateViewNormals(view, 0, options, &degenerate).size(), 0u);
    EXPECT_EQ(degenerate, 0u);  // no reading is not a degenerate normal
  }
}

TEST(NormalGuards, KeptNormalsAreUnitAndFaceTheSensor) {
  // A tilted plane seen by the sensor: every kept normal is finite, unit and oriented; kept plus
  // dropped accounts for every valid point.
  OrganizedView view;
  view.width = 24;
  view.height = 18;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const float x = 0.01f * float(u - 12), y = 0.01f * float(v - 9);
      view.points_in_camera.emplace_back(x, y, 1.5f + 0.3f * x);
    }
  }
  for (const NormalMethod method :
       {NormalMethod::kKnnPlaneFit, NormalMethod::kIntegralAverageGradient,
        NormalMethod::kIntegralCovariance}) {
    ReconstructOptions options;
    options.normal_method = method;
    options.normal_smoothing_px = 3.0;
    size_t degenerate = 0;
    const OrientedCloud cloud = EstimateViewNormals(view, 0, options, &degenerate);
    EXPECT_GT(cloud.size(), 0u) << int(method);
    EXPECT_EQ(cloud.size() + degenerate, view.points_in_camera.size()) << int(method);
    ExpectUnitNormalsTowardsSensor(cloud);
  }
}

}  // namespace
}  // namespace cylhon
