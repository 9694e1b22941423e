// The reconstruction on a real Kinect v1 frame: PCL's five_people.pcd (one view, five people seen from
// behind in a corridor; data/pcl/PROVENANCE.md). Only one Kinect, so the floor is estimated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/log.h"

#include "cpc/reconstruct.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

const std::string kPcd = std::string(CYLHON_DATA_DIR) + "/pcl/five_people.pcd";

// The ground plane given in data/pcl/PROVENANCE.md, in the camera frame (a x + b y + c z + d = 0).
const Eigen::Vector4d kGroundInCamera(-0.0103586, 0.997011, 0.0765573, -1.26614);

Calibration OneKinect() {
  KinectCalibration kinect;
  kinect.intrinsics.fx = kinect.intrinsics.fy = 525.0;  // as PCL's people test uses
  Calibration calibration;
  calibration.kinects.push_back(kinect);  // world = camera frame: the floor is not fixed
  return calibration;
}

// One Kinect: the floor is estimated. The people stand close together (two nearly touch), so the
// clustering tolerance is finer than the default multi-Kinect one.
ReconstructOptions RealFrameOptions(double cluster_tolerance_m = 0.025) {
  ReconstructOptions options;
  options.estimate_floor = true;
  options.cluster_tolerance_m = cluster_tolerance_m;
  return options;
}

// Candidates that look like one standing person: top 1.3-2.1 m above the floor, reaching down near
// it, at most 1 m across (two people side by side are wider), within `max_distance_m` of the camera
// on the floor (the five people stand 1.9-2.8 m away; the corridor goes on behind them).
int PersonSized(const std::vector<FrameCandidate>& candidates, bool print, double max_distance_m = 3.5) {
  int person_sized = 0;
  for (const auto& candidate : candidates) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double z_min = 1e9, z_max = -1e9;
    for (const auto& point : candidate.cpc.points_in_world) {
      centroid += point.cast<double>();
      z_min = std::min<double>(z_min, point.z());
      z_max = std::max<double>(z_max, point.z());
    }
    centroid /= candidate.cpc.points_in_world.size();
    double radius_m = 0;
    for (const auto& point : candidate.cpc.points_in_world) {
      radius_m = std::max(radius_m, (point.head<2>().cast<double>() - centroid.head<2>()).norm());
    }
    if (print) {
      std::printf("  candidate: %zu points, centroid (%.2f, %.2f, %.2f), z %.2f..%.2f, diameter %.2f\n",
                  candidate.cpc.points_in_world.size(), centroid.x(), centroid.y(), centroid.z(),
                  z_min, z_max, 2 * radius_m);
    }
    // The camera is above the aligned world's origin (EstimateFloorAlignment moves only z).
    if (z_max > 1.3 && z_max < 2.1 && z_min < 0.5 && 2 * radius_m < 1.0 &&
        centroid.head<2>().norm() < max_distance_m) {
      ++person_sized;
    }
  }
  return person_sized;
}

OrganizedView Load() {
  OrganizedView view = ReadPcdView(kPcd);  // vendored in the repository; throws if missing
  for (auto& point : view.points_in_camera) {
    if (!(point.z() >= 0.4 && point.z() <= 6.0)) point.setConstant(NAN);
  }
  return view;
}

TEST(FivePeople, FloorEstimateAgreesWithTheGivenGroundPlane) {
  const OrganizedView view = Load();
  ASSERT_GT(view.width, 0) << kPcd;
  std::vector<Eigen::Vector3f> points;
  for (const auto& point : Subsample(view, 2).points_in_camera) {
    if (std::isfinite(point.z())) points.push_back(point);
  }
  const Rigid3 aligned_from_camera = EstimateFloorAlignment(
      points, Eigen::Vector3d(0, -1, 0), Eigen::Vector3d::Zero(), RealFrameOptions());
  // The estimated up (z of the aligned frame) in the camera frame vs the given plane normal,
  // oriented towards the camera (which is above the floor).
  const Eigen::Vector3d up_in_camera = aligned_from_camera.Inverse().RotationMatrix().col(2);
  Eigen::Vector3d given_normal = kGroundInCamera.head<3>().normalized();
  double given_offset = kGroundInCamera[3] / kGroundInCamera.head<3>().norm();
  if (given_offset < 0) {
    given_normal = -given_normal;
    given_offset = -given_offset;
  }
  const double angle_deg = std::acos(std::min(1.0, up_in_camera.dot(given_normal))) * 180.0 / M_PI;
  const double camera_height_m = (aligned_from_camera * Eigen::Vector3d::Zero()).z();
  std::printf("floor: %.2f deg from the given normal, camera %.3f m above it (given %.3f m)\n",
              angle_deg, camera_height_m, given_offset);
  EXPECT_LT(angle_deg, 2.0);
  EXPECT_NEAR(camera_height_m, given_offset, 0.05);
}

TEST(FivePeople, PeopleComeOutAsTheirOwnCandidates) {
  const OrganizedView view = Load();
  ASSERT_GT(view.width, 0) << kPcd;
  FrameReport report;
  if (std::getenv("CYLHON_DEBUG")) spdlog::set_level(spdlog::level::debug);
  const auto candidates = ReconstructFrame({view}, OneKinect(), RealFrameOptions(), &report);
  std::printf("%zu candidates, %d planes removed, %d clusters (%d rejected), %.0f ms\n",
              candidates.size(), report.planes_removed, report.clusters_found,
              report.clusters_rejected, report.TotalMs());
  std::printf("stages (ms): normals %.1f, fusion %.1f, planes %.1f, clusters %.1f; %zu points fused, "
              "%zu after planes\n",
              report.normals_ms, report.fusion_ms, report.plane_removal_ms, report.clustering_ms,
              report.fused_points, report.points_after_planes);
  const int person_sized = PersonSized(candidates, true);
  std::printf("five_people.pcd: %d person-sized candidates within 3.5 m of the camera (5 people there)\n",
              person_sized);
  EXPECT_EQ(person_sized, 5);  // each person one candidate: none merged, none split

  // At the default (multi-Kinect) tolerance the nearly touching people merge in pairs (reported, the
  // reason RealFrameOptions uses a finer one for a single real view).
  const int at_default = PersonSized(
      ReconstructFrame({view}, OneKinect(), RealFrameOptions(ReconstructOptions().cluster_tolerance_m)),
      false);
  std::printf("five_people.pcd at the default cluster_tolerance_m = %.3f: %d of 5\n",
              ReconstructOptions().cluster_tolerance_m, at_default);
  EXPECT_LE(at_default, person_sized);
}

}  // namespace
}  // namespace cylhon
