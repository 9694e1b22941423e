#include "calib/stage_b.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <cmath>

#include "calib/point_to_plane_cost.h"
#include "calib/scene_alignment.h"
#include "calib/sphere_centre_cost.h"
#include "core/error.h"
#include "core/log.h"

namespace cylhon {
namespace {

double RmsMm(const std::vector<SceneMatch>& matches, const std::vector<Rigid3>& world_from_kinect) {
  if (matches.empty()) return 0.0;
  double sum_sq = 0;
  for (const SceneMatch& match : matches)
    sum_sq += std::pow(MatchDistance(match, world_from_kinect), 2);
  return std::sqrt(sum_sq / matches.size()) * 1e3;
}

double LargestChange(const std::vector<Rigid3>& before, const std::vector<Rigid3>& after) {
  double change = 0;
  for (size_t k = 0; k < before.size(); ++k) {
    // Rotation as the displacement it causes 1 m away, so that both parts are metres.
    change = std::max(change, (before[k].translation - after[k].translation).norm());
    change =
        std::max(change, RotationDifferenceDeg(before[k], after[k]) * 3.14159265358979 / 180.0);
  }
  return change;
}

}  // namespace

StageBReport RefineOnScene(const std::vector<SceneCapture>& scene,
                           const std::vector<Intrinsics>& intrinsics,
                           const CalibrateOptions& options,
                           const std::vector<SphereTerm>& sphere_terms,
                           std::vector<Eigen::Vector3d>* centres_in_world,
                           std::vector<Rigid3>* world_from_kinect) {
  const size_t kinects = intrinsics.size();
  CYLHON_CHECK(world_from_kinect->size() == kinects);
  if (kinects < 2) throw Error("[calibrate] stage_b = true needs at least two Kinects");
  if (scene.empty()) throw Error("[calibrate] stage_b = true: no scene captures to align");
  const SceneAlignmentOptions alignment = options.SceneAlignment();
  StageBReport report;
  report.captures = static_cast<int>(scene.size());

  // The local planes of every capture, once (they live in each Kinect's own frame).
  std::vector<std::vector<ScenePlanes>> planes(scene.size());
  for (size_t c = 0; c < scene.size(); ++c) {
    const SceneCapture& capture = scene[c];
    if (capture.depth_mm.size() != kinects) {
      throw Error(capture.source + ": holds " + std::to_string(capture.depth_mm.size()) +
                  " Kinects' frames (expected " + std::to_string(kinects) + ")");
    }
    for (size_t k = 0; k < kinects; ++k) {
      const size_t pixels = static_cast<size_t>(intrinsics[k].width) * intrinsics[k].height;
      if (capture.depth_mm[k].size() != pixels) {
        throw Error(capture.source + ": kinect" + std::to_string(k + 1) + "'s frame has " +
                    std::to_string(capture.depth_mm[k].size()) + " pixels (expected " +
                    std::to_string(intrinsics[k].width) + "x" +
                    std::to_string(intrinsics[k].height) + ")");
      }
      planes[c].push_back(FitScenePlanes(capture.depth_mm[k], intrinsics[k], alignment));
      report.planes += planes[c].back().ValidCount();
    }
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  std::vector<SceneMatch> matches;
  for (int round = 0; round < options.stage_b_rounds; ++round) {
    // Re-match under the current poses (the outer loop of an ICP).
    matches.clear();
    for (size_t c = 0; c < scene.size(); ++c) {
      const std::vector<SceneMatch> capture_matches =
          MatchScene(planes[c], intrinsics, *world_from_kinect, alignment);
      matches.insert(matches.end(), capture_matches.begin(), capture_matches.end());
    }
    if (matches.empty()) {
      throw Error(scene.front().source + " (and " + std::to_string(scene.size() - 1) +
                  " more captures): stage B found no surface two Kinects both see (" +
                  std::to_string(report.planes) + " local planes; stage_b_max_distance_m = " +
                  std::to_string(options.stage_b_max_distance_m) + ")");
    }
    if (round == 0) report.rms_before_mm = RmsMm(matches, *world_from_kinect);

    std::vector<PoseBlocks> poses;
    for (const Rigid3& pose : *world_from_kinect) poses.emplace_back(pose);
    ceres::Problem problem;
    AddSphereTerms(sphere_terms, options.huber_scale_sigmas, &poses, centres_in_world, &problem);
    // stage_b_weight scales the information of every plane residual (1: maximum likelihood).
    const double sigma_scale = 1.0 / std::sqrt(options.stage_b_weight);
    for (const SceneMatch& match : matches) {
      PoseBlocks& pose_i = poses[match.kinect_i];
      PoseBlocks& pose_j = poses[match.kinect_j];
      problem.AddResidualBlock(
          PointToPlaneCost::Create(match.point_in_kinect_i, match.plane_point_in_kinect_j,
                                   match.plane_normal_in_kinect_j, match.sigma_m * sigma_scale),
          new ceres::CauchyLoss(options.stage_b_cauchy_scale_sigmas), pose_i.rotation_xyzw,
          pose_i.translation, pose_j.rotation_xyzw, pose_j.translation);
    }
    for (PoseBlocks& pose : poses) {
      if (problem.HasParameterBlock(pose.rotation_xyzw)) {
        problem.SetManifold(pose.rotation_xyzw, new ceres::EigenQuaternionManifold);
      }
    }
    // The gauge, as in stage A: Kinect 1 held constant.
    if (problem.HasParameterBlock(poses[0].rotation_xyzw)) {
      problem.SetParameterBlockConstant(poses[0].rotation_xyzw);
      problem.SetParameterBlockConstant(poses[0].translation);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    report.solver_summary = summary.BriefReport();
    if (!summary.IsSolutionUsable())
      throw Error("calibrate stage B: Ceres failed: " + summary.BriefReport());
    std::vector<Rigid3> refined;
    for (const PoseBlocks& pose : poses) refined.push_back(pose.ToRigid3());
    const double change = LargestChange(*world_from_kinect, refined);
    *world_from_kinect = refined;
    report.rounds = round + 1;
    spdlog::debug("calibrate stage B round {}: {} matches, largest pose change {:.3g} m", round + 1,
                  matches.size(), change);
    if (change < 1e-6) break;
  }
  report.matches = static_cast<int>(matches.size());
  report.rms_after_mm = RmsMm(matches, *world_from_kinect);
  return report;
}

}  // namespace cylhon
