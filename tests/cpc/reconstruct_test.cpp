// The reconstruction on analytic scenes (floor, walls, a person-sized cylinder, a box) seen by three
// virtual Kinects: one candidate at the right place, planes removed, normals towards the sensors.
#include "cpc/reconstruct.h"

#include <gtest/gtest.h>

#include <string>

#include <cmath>

#include "cpc/stages.h"
#include "cpc/synthetic_scene.h"

namespace cylhon {
namespace {

Calibration ThreeKinects() { return RingOfKinects(3, 2.5, 2.2, Eigen::Vector3d(0, 0, 0.9)); }

std::vector<DepthImage> Render(const SyntheticScene& scene, const Calibration& calibration,
                               double noise_sigma_m = 0.0) {
  std::vector<DepthImage> depths;
  for (size_t k = 0; k < calibration.kinects.size(); ++k) {
    depths.push_back(RenderDepth(scene, calibration.kinects[k], 8.0, noise_sigma_m, 100 + k));
  }
  return depths;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& point : points) sum += point.cast<double>();
  return sum / static_cast<double>(points.size());
}

SyntheticScene RoomWithPerson(const Eigen::Vector2d& person_xy) {
  SyntheticScene scene = SyntheticScene::Room(3.0);
  scene.cylinders.push_back({person_xy, 0.2, 1.7});
  return scene;
}

TEST(Reconstruct, OnePersonInARoomGivesExactlyOneCandidateAtItsPlace) {
  const Calibration calibration = ThreeKinects();
  for (const Eigen::Vector2d& person_xy : {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-0.5, 0.4)}) {
    FrameReport report;
    const auto candidates = ReconstructDepthFrame(Render(RoomWithPerson(person_xy), calibration),
                                                  calibration, ReconstructOptions(), &report);
    ASSERT_EQ(candidates.size(), 1u) << "clusters found " << report.clusters_found << ", rejected "
                                     << report.clusters_rejected << ", planes " << report.planes_removed;
    const Eigen::Vector3d centroid = Centroid(candidates[0].cpc.points_in_world);
    // Only the surface is seen, so the centroid sits within the radius of the axis.
    EXPECT_LT((centroid.head<2>() - person_xy).norm(), 0.2);
    EXPECT_NEAR(centroid.z(), 0.85, 0.25);
    EXPECT_GE(report.planes_removed, 3);  // the floor and the walls
    EXPECT_EQ(candidates[0].cpc.view, -1);
    EXPECT_EQ(candidates[0].views.size(), 3u);  // every Kinect sees the person
    size_t view_points = 0;
    for (const auto& view : candidates[0].views) view_points += view.points_in_world.size();
    EXPECT_LE(view_points, candidates[0].cpc.points_in_world.size());
    // Every point is on the person's surface: plane removal left nothing of floor or walls.
    for (const auto& point : candidates[0].cpc.points_in_world) {
      const double radial_m = (point.head<2>().cast<double>() - person_xy).norm();
      ASSERT_LT(radial_m, 0.2 + 0.03);
      ASSERT_GT(point.z(), -0.03);
      ASSERT_LT(point.z(), 1.7 + 0.03);
    }
  }
}

// Threads share each view's rows in bands (KinectClouds): any count gives one thread's bytes.
TEST(Reconstruct, AnyThreadCountGivesTheSameCandidatesAndCloudAsOne) {
  const Calibration calibration = ThreeKinects();
  std::vector<OrganizedView> views;
  const auto depths = Render(RoomWithPerson(Eigen::Vector2d(0.3, -0.2)), calibration);
  for (size_t k = 0; k < depths.size(); ++k) {
    views.push_back(BackProjectDepth(depths[k], calibration.kinects[k].intrinsics, 0.4, 6.0));
  }
  FrameReport one_report;
  OrientedCloud one_cloud;
  const auto one = ReconstructFrame(views, calibration, ReconstructOptions(), &one_report, &one_cloud, 1);
  ASSERT_FALSE(one.empty());
  for (int threads : {2, 3, 5}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    FrameReport many_report;
    OrientedCloud many_cloud;
    const auto many =
        ReconstructFrame(views, calibration, ReconstructOptions(), &many_report, &many_cloud, threads);
    ASSERT_EQ(one.size(), many.size());
    for (size_t c = 0; c < one.size(); ++c) {
      EXPECT_EQ(one[c].cpc.points_in_world, many[c].cpc.points_in_world);
      EXPECT_EQ(one[c].cpc.normals_in_world, many[c].cpc.normals_in_world);
      ASSERT_EQ(one[c].views.size(), many[c].views.size());
    }
    EXPECT_EQ(one_cloud.points, many_cloud.points);
    EXPECT_EQ(one_cloud.normals, many_cloud.normals);
    EXPECT_EQ(one_cloud.kinect, many_cloud.kinect);
    EXPECT_EQ(one_report.valid_points, many_report.valid_points);
    EXPECT_EQ(one_report.fused_points, many_report.fused_points);
    EXPECT_EQ(one_report.planes_removed, many_report.planes_removed);
    EXPECT_EQ(one_report.clusters_found, many_report.clusters_found);
    EXPECT_EQ(one_report.edge_normals, many_report.edge_normals);
    EXPECT_EQ(one_report.degenerate_normals, many_report.degenerate_normals);
  }
}

TEST(Reconstruct, AViewsRowsInBandsJoinToItsNormals) {
  const Calibration calibration = ThreeKinects();
  const auto depths = Render(RoomWithPerson(Eigen::Vector2d(-0.2, 0.4)), calibration);
  const OrganizedView view = Subsample(
      BackProjectDepth(depths[1], calibration.kinects[1].intrinsics, 0.4, 6.0), 2);
  const ReconstructOptions options;
  size_t whole_degenerate = 0, whole_edge = 0;
  const OrientedCloud whole = EstimateViewNormals(view, 1, options, &whole_degenerate, &whole_edge);
  ASSERT_GT(whole_edge, 0u);
  const std::vector<Eigen::Vector3f> integral = IntegralImageNormals(view, options);
  for (int bands : {1, 2, 7, view.height}) {
    SCOPED_TRACE(std::to_string(bands) + " bands");
    OrientedCloud joined;
    size_t degenerate = 0, edge = 0;
    for (int band = 0; band < bands; ++band) {
      joined.Append(FinishViewNormals(view, integral, 1, options, view.height * band / bands,
                                      view.height * (band + 1) / bands, &degenerate, &edge));
    }
    EXPECT_EQ(joined.points, whole.points);
    EXPECT_EQ(joined.normals, whole.normals);
    EXPECT_EQ(joined.kinect, whole.kinect);
    EXPECT_EQ(degenerate, whole_degenerate);
    EXPECT_EQ(edge, whole_edge);
  }
}

TEST(Reconstruct, NormalsPointTowardsTheSensorThatSawThePoint) {
  const Calibration calibration = ThreeKinects();
  const auto candidates = ReconstructDepthFrame(
      Render(RoomWithPerson(Eigen::Vector2d(0.1, 0.1)), calibration), calibration, ReconstructOptions());
  ASSERT_EQ(candidates.size(), 1u);
  for (const Candidate& view : candidates[0].views) {
    const Eigen::Vector3f sensor_in_world =
        calibration.kinects[view.view - 1].world_from_kinect.translation.cast<float>();
    ASSERT_EQ(view.points_in_world.size(), view.normals_in_world.size());
    for (size_t i = 0; i < view.points_in_world.size(); ++i) {
      EXPECT_NEAR(view.normals_in_world[i].norm(), 1.0f, 1e-4f);
      ASSERT_GT(view.normals_in_world[i].dot(sensor_in_world - view.points_in_world[i]), 0.0f);
    }
  }
}

TEST(Reconstruct, EmptyRoomYieldsNoCandidate) {
  const Calibration calibration = ThreeKinects();
  FrameReport report;
  const auto candidates = ReconstructDepthFrame(Render(SyntheticScene::Room(3.0), calibration),
                                                calibration, ReconstructOptions(), &report);
  EXPECT_TRUE(candidates.empty()) << candidates.size() << " candidates";
  EXPECT_GE(report.planes_removed, 5);
}

TEST(Reconstruct, ViewWithoutReadingsIsHandled) {
  const Calibration calibration = ThreeKinects();
  auto depths = Render(RoomWithPerson(Eigen::Vector2d(0.0, 0.0)), calibration);
  std::fill(depths[1].depth_mm.begin(), depths[1].depth_mm.end(), 0);
  FrameReport report;
  const auto candidates = ReconstructDepthFrame(depths, calibration, ReconstructOptions(), &report);
  ASSERT_EQ(candidates.size(), 1u);
  for (const auto& view : candidates[0].views) EXPECT_NE(view.view, 2);

  // All views without readings: nothing to reconstruct, no candidate, no error.
  for (auto& depth : depths) std::fill(depth.depth_mm.begin(), depth.depth_mm.end(), 0);
  EXPECT_TRUE(ReconstructDepthFrame(depths, calibration, ReconstructOptions()).empty());
}

TEST(Reconstruct, BoxAndPersonAreMatchedToTheirLabels) {
  const Calibration calibration = ThreeKinects();
  SyntheticScene scene = RoomWithPerson(Eigen::Vector2d(0.6, 0.0));
  scene.boxes.push_back({Eigen::Vector3d(-0.9, -0.3, 0.0), Eigen::Vector3d(-0.4, 0.1, 0.8)});
  auto candidates =
      ReconstructDepthFrame(Render(scene, calibration), calibration, ReconstructOptions());
  ASSERT_EQ(candidates.size(), 2u);
  FrameLabel person{"s001", 7, "human", "p01", 90.0, "train", 0.6, 0.0, 0.2, 1.7, "standing"};
  FrameLabel box{"s001", 7, "object", "box", NAN, "train", -0.65, -0.1, 0.32, 0.8, ""};
  MatchLabels(&candidates, {person, box}, person.SampleId(), ReconstructOptions());
  int humans = 0, objects = 0;
  for (const auto& candidate : candidates) {
    EXPECT_EQ(candidate.cpc.sample_id, "s001/7");
    if (candidate.cpc.label == 1) {
      ++humans;
      EXPECT_EQ(candidate.cpc.subject, "p01");
      EXPECT_FLOAT_EQ(candidate.cpc.frontal_deg, 90.0f);
      for (const auto& view : candidate.views) EXPECT_EQ(view.label, 1);
    } else if (candidate.cpc.label == 0) {
      ++objects;
      EXPECT_EQ(candidate.cpc.subject, "box");
      EXPECT_TRUE(std::isnan(candidate.cpc.frontal_deg));
    }
  }
  EXPECT_EQ(humans, 1);
  EXPECT_EQ(objects, 1);

  // A label far from every cluster matches nothing: both become background remnants.
  FrameLabel elsewhere = person;
  elsewhere.x_m = 2.5;
  MatchLabels(&candidates, {elsewhere}, elsewhere.SampleId(), ReconstructOptions());
  for (const auto& candidate : candidates) EXPECT_EQ(candidate.cpc.label, -1);
}

TEST(Reconstruct, EveryNormalMethodFindsThePerson) {
  const Calibration calibration = ThreeKinects();
  const auto depths = Render(RoomWithPerson(Eigen::Vector2d(-0.2, 0.3)), calibration, 0.003);
  for (NormalMethod method : {NormalMethod::kIntegralAverageGradient, NormalMethod::kIntegralCovariance,
                              NormalMethod::kKnnPlaneFit}) {
    ReconstructOptions options;
    options.normal_method = method;
    options.pixel_stride = method == NormalMethod::kKnnPlaneFit ? 4 : 2;
    const auto candidates = ReconstructDepthFrame(depths, calibration, options);
    ASSERT_EQ(candidates.size(), 1u) << static_cast<int>(method);
    EXPECT_LT((Centroid(candidates[0].cpc.points_in_world).head<2>() - Eigen::Vector2d(-0.2, 0.3)).norm(),
              0.2);
  }
}

TEST(Reconstruct, MismatchedViewCountIsAnError) {
  const Calibration calibration = ThreeKinects();
  auto depths = Render(SyntheticScene::Room(3.0), calibration);
  depths.pop_back();
  EXPECT_THROW(ReconstructDepthFrame(depths, calibration, ReconstructOptions()), Error);
}

}  // namespace
}  // namespace cylhon
