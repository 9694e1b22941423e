// FillDropouts and the filled integral-image normals (configs/realtime.ini): one-pixel dropouts on
// a surface are filled with their neighbours' mean, gaps across a depth edge and wider holes are
// not; the filled pixels only feed the window sums, so the points are the view's readings and their
// normals still those of the surface, with fewer edge fallbacks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/rng.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A pinhole view (f = 100 px) of the tilted plane z = 2 + 0.3 x.
OrganizedView TiltedPlane(int width, int height) {
  OrganizedView view;
  view.width = width;
  view.height = height;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float ray_x = (u - width / 2.0f) / 100.0f, ray_y = (v - height / 2.0f) / 100.0f;
      const float z = 2.0f / (1.0f - 0.3f * ray_x);
      view.points_in_camera.emplace_back(ray_x * z, ray_y * z, z);
    }
  }
  return view;
}

Eigen::Vector3f& At(OrganizedView* view, int u, int v) {
  return view->points_in_camera[static_cast<size_t>(v) * view->width + u];
}

TEST(FillDropouts, FillsOnePixelGapsOnASurfaceOnly) {
  OrganizedView view = TiltedPlane(20, 10);
  const OrganizedView intact = view;
  At(&view, 5, 5) = Eigen::Vector3f::Constant(kNaN);  // a dropout on the plane
  for (int u : {10, 11})                              // a hole of 2 x 2 pixels
    for (int v : {3, 4}) At(&view, u, v) = Eigen::Vector3f::Constant(kNaN);
  At(&view, 15, 7) = Eigen::Vector3f::Constant(kNaN);  // a dropout at a depth edge:
  At(&view, 16, 7).z() += 1.0f;                        // its right neighbour is far behind
  At(&view, 15, 8).z() += 1.0f;                        // and so is the one below
  const OrganizedView filled = FillDropouts(view, 0.02);
  const Eigen::Vector3f mean = 0.5f * (At(&view, 4, 5) + At(&view, 6, 5));
  EXPECT_EQ(filled.points_in_camera[5 * 20 + 5], mean);
  EXPECT_NEAR((mean - intact.points_in_camera[5 * 20 + 5]).norm(), 0.0f, 1e-3f);
  for (int u : {10, 11})
    for (int v : {3, 4}) EXPECT_FALSE(filled.points_in_camera[v * 20 + u].allFinite());
  EXPECT_FALSE(filled.points_in_camera[7 * 20 + 15].allFinite());
  // Every reading is kept as it was.
  for (size_t i = 0; i < view.points_in_camera.size(); ++i) {
    if (view.points_in_camera[i].allFinite()) {
      EXPECT_EQ(filled.points_in_camera[i], view.points_in_camera[i]);
    }
  }
}

TEST(FillDropouts, TheFilledNormalsAreTheSurfacesWithFewerFallbacks) {
  OrganizedView view = TiltedPlane(80, 60);
  Rng rng(5);
  std::uniform_int_distribution<int> column(0, 79), row(0, 59);
  for (int d = 0; d < 120; ++d) At(&view, column(rng), row(rng)) = Eigen::Vector3f::Constant(kNaN);
  size_t readings = 0;
  for (const auto& point : view.points_in_camera) readings += point.allFinite();
  const Eigen::Vector3f plane_normal =
      Eigen::Vector3f(0.3f, 0.0f, -1.0f).normalized();  // to the sensor
  ReconstructOptions options;
  size_t plain_fallbacks = 0, filled_fallbacks = 0, plain_dropped = 0, filled_dropped = 0;
  const OrientedCloud plain =
      EstimateViewNormals(view, 0, options, &plain_dropped, &plain_fallbacks);
  options.normal_method = NormalMethod::kIntegralAverageGradientFilled;
  const OrientedCloud filled =
      EstimateViewNormals(view, 0, options, &filled_dropped, &filled_fallbacks);
  EXPECT_EQ(filled.size() + filled_dropped, readings);  // the points are the readings, no more
  EXPECT_EQ(plain.size() + plain_dropped, readings);
  // The image border (no window) takes the fallback either way; the dropouts' windows no more.
  EXPECT_LT(filled_fallbacks, plain_fallbacks * 2 / 3);
  for (size_t i = 0; i < filled.size(); ++i) {
    EXPECT_GT(filled.normals[i].dot(plane_normal), std::cos(3.0 * M_PI / 180.0)) << "point " << i;
  }
}

}  // namespace
}  // namespace cylhon
