#include "calib/calibrate.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "calib/floor_plane.h"
#include "calib/solver_blocks.h"
#include "calib/sphere_centre_cost.h"
#include "calib/stage_b.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Detections = std::vector<std::vector<SphereDetection>>;  // [kinect][position]

// RMS (mm) of each detection's world centre about its position's mean, overall and per Kinect.
void CentreDisagreement(const Detections& detections, const std::vector<char>& position_used,
                        const std::vector<Rigid3>& world_from_kinect, double* rms_mm,
                        std::vector<double>* rms_per_kinect_mm) {
  const size_t kinects = detections.size();
  std::vector<double> sum_sq(kinects, 0.0);
  std::vector<int> count(kinects, 0);
  for (size_t m = 0; m < position_used.size(); ++m) {
    if (!position_used[m]) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int observers = 0;
    for (size_t k = 0; k < kinects; ++k) {
      if (!detections[k][m].found) continue;
      mean += world_from_kinect[k] * detections[k][m].centre_in_kinect;
      ++observers;
    }
    mean /= observers;
    for (size_t k = 0; k < kinects; ++k) {
      if (!detections[k][m].found) continue;
      sum_sq[k] += (world_from_kinect[k] * detections[k][m].centre_in_kinect - mean).squaredNorm();
      ++count[k];
    }
  }
  double total_sq = 0;
  int total = 0;
  rms_per_kinect_mm->assign(kinects, 0.0);
  for (size_t k = 0; k < kinects; ++k) {
    total_sq += sum_sq[k];
    total += count[k];
    if (count[k] > 0) (*rms_per_kinect_mm)[k] = std::sqrt(sum_sq[k] / count[k]) * 1e3;
  }
  *rms_mm = total > 0 ? std::sqrt(total_sq / total) * 1e3 : 0.0;
}

// S with Sᵀ S = Σ⁻¹ for one detection's stage A residual (sphere_centre_cost.h): from the sphere
// fit's covariance, or σ = 1 mm for every detection without weight_by_covariance (or a degenerate
// one).
Eigen::Matrix3d CentreSqrtInformation(const SphereDetection& detection,
                                      const CalibrateOptions& options) {
  constexpr double kUniformSigmaM = 1e-3;
  if (!options.weight_by_covariance) return Eigen::Matrix3d::Identity() / kUniformSigmaM;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(
      detection.centre_covariance_in_kinect);
  if (solver.info() != Eigen::Success || !(solver.eigenvalues().minCoeff() > 0)) {
    return Eigen::Matrix3d::Identity() / kUniformSigmaM;
  }
  return solver.operatorInverseSqrt();
}

void CheckInput(const std::vector<KinectTargetFrames>& frames_per_kinect,
                const Calibration& initial) {
  if (frames_per_kinect.empty()) throw Error("calibrate: no Kinect frames given");
  if (frames_per_kinect.size() != initial.kinects.size()) {
    throw Error(frames_per_kinect.front().source + ": the recording has " +
                std::to_string(frames_per_kinect.size()) +
                " Kinects but the initial calibration names " +
                std::to_string(initial.kinects.size()) + " (expected the same count)");
  }
  const size_t positions = frames_per_kinect.front().depth_mm.size();
  for (size_t k = 0; k < frames_per_kinect.size(); ++k) {
    const KinectTargetFrames& frames = frames_per_kinect[k];
    if (frames.depth_mm.empty()) throw Error(frames.source + ": no calibration-target frames");
    if (frames.depth_mm.size() != positions) {
      throw Error(frames.source + ": holds " + std::to_string(frames.depth_mm.size()) +
                  " frames but " + frames_per_kinect.front().source + " holds " +
                  std::to_string(positions) +
                  " (expected one frame per sphere position, the same in every Kinect)");
    }
    const Intrinsics& intrinsics = initial.kinects[k].intrinsics;
    const size_t pixels = static_cast<size_t>(intrinsics.width) * intrinsics.height;
    for (size_t m = 0; m < positions; ++m) {
      if (frames.depth_mm[m].size() != pixels) {
        throw Error(frames.source + ": frame " + std::to_string(m) + " has " +
                    std::to_string(frames.depth_mm[m].size()) + " pixels (expected " +
                    std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height) +
                    " as in the calibration's kinect" + std::to_string(k + 1) + ")");
      }
    }
  }
}

// Every Kinect must reach Kinect 1 through shared positions, else its pose floats freely.
void CheckConnected(const Detections& detections, const std::vector<char>& position_used,
                    const std::vector<KinectTargetFrames>& frames_per_kinect) {
  const size_t kinects = detections.size();
  std::vector<char> reached(kinects, 0);
  reached[0] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t m = 0; m < position_used.size(); ++m) {
      if (!position_used[m]) continue;
      bool touches = false;
      for (size_t k = 0; k < kinects; ++k)
        touches = touches || (reached[k] && detections[k][m].found);
      if (!touches) continue;
      for (size_t k = 0; k < kinects; ++k) {
        if (!reached[k] && detections[k][m].found) reached[k] = grew = 1;
      }
    }
  }
  for (size_t k = 0; k < kinects; ++k) {
    if (!reached[k]) {
      throw Error(frames_per_kinect[k].source + ": shares no sphere position with " +
                  frames_per_kinect[0].source + " (directly or through other Kinects)");
    }
  }
}

}  // namespace

CalibrationResult Calibrate(const std::vector<KinectTargetFrames>& frames_per_kinect,
                            const Calibration& initial, const CalibrateOptions& options,
                            uint64_t seed, const std::vector<SceneCapture>& scene) {
  const std::string problem = options.Check();
  if (!problem.empty()) throw Error("[calibrate] " + problem);
  CheckInput(frames_per_kinect, initial);
  const size_t kinects = frames_per_kinect.size();
  const size_t positions = frames_per_kinect.front().depth_mm.size();
  const SphereDetectorOptions detector = options.Detector();

  // 1. The sphere in every frame, against the static room (per-pixel median over the session).
  Detections detections(kinects);
  std::vector<std::vector<uint16_t>> backgrounds(kinects);
  CalibrationReport report;
  report.positions = static_cast<int>(positions);
  report.kinects.resize(kinects);
  for (size_t k = 0; k < kinects; ++k) {
    backgrounds[k] = BackgroundDepth(frames_per_kinect[k].depth_mm);
    for (size_t m = 0; m < positions; ++m) {
      const std::string frame_id =
          "calibration_target/kinect" + std::to_string(k + 1) + "/" + std::to_string(m);
      detections[k].push_back(DetectSphere(frames_per_kinect[k].depth_mm[m],
                                           initial.kinects[k].intrinsics, detector,
                                           SeedFor(seed, frame_id), backgrounds[k]));
      const SphereDetection& found = detections[k].back();
      if (found.found) {
        ++report.kinects[k].detections;
        spdlog::debug(
            "{} frame {}: sphere at ({:.4f}, {:.4f}, {:.4f}) m, {} inliers, rms {:.2f} mm",
            frames_per_kinect[k].source, m, found.centre_in_kinect.x(), found.centre_in_kinect.y(),
            found.centre_in_kinect.z(), found.inlier_count, found.rms_m * 1e3);
      } else {
        spdlog::debug("{} frame {}: no sphere ({})", frames_per_kinect[k].source, m, found.reason);
      }
    }
    if (report.kinects[k].detections == 0) {
      throw Error(frames_per_kinect[k].source + ": the sphere (radius " +
                  std::to_string(options.sphere_radius_m) + " m) was found in none of its " +
                  std::to_string(positions) + " frames (first: " + detections[k].front().reason +
                  ")");
    }
  }
  // The radius the sensors see (the target's tolerance, the sensors' scale): every centre is fitted
  // again with it, so that a wrong nominal radius does not move each centre along its line of
  // sight.
  report.sphere_radius_m = options.sphere_radius_m;
  if (options.session_radius && !options.refine_radius) {
    std::vector<SphereDetection> all;
    for (const auto& kinect_detections : detections)
      all.insert(all.end(), kinect_detections.begin(), kinect_detections.end());
    report.sphere_radius_m = SessionRadius(all, options.sphere_radius_m, &report.radius_detections);
    SphereDetectorOptions session_detector = detector;
    session_detector.radius_m = report.sphere_radius_m;
    for (size_t k = 0; k < kinects; ++k) {
      report.kinects[k].detections = 0;
      for (size_t m = 0; m < positions; ++m) {
        if (!detections[k][m].found) continue;
        detections[k][m] =
            RefitSphere(frames_per_kinect[k].depth_mm[m], initial.kinects[k].intrinsics,
                        session_detector, detections[k][m], backgrounds[k]);
        if (detections[k][m].found) {
          ++report.kinects[k].detections;
        } else {
          spdlog::debug("{} frame {}: lost at the session radius ({})", frames_per_kinect[k].source,
                        m, detections[k][m].reason);
        }
      }
    }
    if (std::abs(report.sphere_radius_m - options.sphere_radius_m) >
        0.05 * options.sphere_radius_m) {
      spdlog::warn(
          "calibrate: the sphere's radius looks like {:.4f} m, not sphere_radius_m = {:.4f} m",
          report.sphere_radius_m, options.sphere_radius_m);
    }
  }
  std::vector<char> position_used(positions, 0);
  for (size_t m = 0; m < positions; ++m) {
    int observers = 0;
    for (size_t k = 0; k < kinects; ++k) observers += detections[k][m].found ? 1 : 0;
    position_used[m] = observers >= 2 || kinects == 1;
    report.positions_used += position_used[m] ? 1 : 0;
  }
  for (size_t k = 0; k < kinects; ++k) {
    for (size_t m = 0; m < positions; ++m) {
      report.kinects[k].detections_used += (position_used[m] && detections[k][m].found) ? 1 : 0;
    }
    if (report.kinects[k].detections_used < options.min_positions) {
      throw Error(frames_per_kinect[k].source + ": the sphere was found at only " +
                  std::to_string(report.kinects[k].detections_used) +
                  " positions another Kinect also saw (need min_positions = " +
                  std::to_string(options.min_positions) + ")");
    }
  }
  CheckConnected(detections, position_used, frames_per_kinect);

  // 2. Gauge. Kinect 1 is held constant (the centres fix only relative poses; without this every
  // pose could move together). Before that, the world is levelled on the floor Kinect 1 sees, so
  // that the refined world still has the floor at z = 0 and z up — which the centres cannot tell.
  Rigid3 new_world_from_world;
  report.gauge = "kinect1 held at its initial pose (world = initial world)";
  if (options.floor_from_kinect1) {
    FloorFitOptions floor_options;
    floor_options.max_tilt_deg = options.floor_max_tilt_deg;
    const std::vector<uint16_t>& floor_depth =
        backgrounds[0].empty() ? frames_per_kinect[0].depth_mm.front() : backgrounds[0];
    const FloorFit floor =
        FitFloor(floor_depth, initial.kinects[0].intrinsics, initial.kinects[0].world_from_kinect,
                 floor_options, SeedFor(seed, "calibration_target/kinect1/floor"));
    if (floor.found) {
      new_world_from_world = LevelWorldOnFloor(floor, initial.kinects[0].world_from_kinect);
      std::ostringstream gauge;
      gauge.precision(3);
      gauge << std::fixed
            << "kinect1 held constant after levelling the world on the floor kinect1 sees ("
            << floor.inlier_count << " points, rms " << floor.rms_m * 1e3 << " mm; tilt "
            << 2.0 * std::acos(std::min(1.0, std::abs(new_world_from_world.rotation.w()))) * 180.0 /
                   kPi
            << " deg, shift " << new_world_from_world.translation.z() * 1e3 << " mm)";
      report.gauge = gauge.str();
    } else {
      spdlog::warn("{}: no floor found; the world is kinect1's initial pose",
                   frames_per_kinect[0].source);
      report.gauge = "kinect1 held at its initial pose (no floor found in kinect1's view)";
    }
  }

  // 3. Stage A.
  std::vector<Rigid3> initial_poses, start_poses;
  for (const auto& kinect : initial.kinects) {
    initial_poses.push_back(kinect.world_from_kinect);
    start_poses.push_back(new_world_from_world * kinect.world_from_kinect);
  }
  std::vector<double> rms_per_kinect;
  CentreDisagreement(detections, position_used, start_poses, &report.rms_before_mm,
                     &rms_per_kinect);
  for (size_t k = 0; k < kinects; ++k) report.kinects[k].rms_before_mm = rms_per_kinect[k];

  std::vector<SphereTerm> sphere_terms;
  std::vector<Eigen::Vector3d> centres_in_world(positions, Eigen::Vector3d::Zero());
  for (size_t m = 0; m < positions; ++m) {
    if (!position_used[m]) continue;
    int observers = 0;
    for (size_t k = 0; k < kinects; ++k) {
      if (!detections[k][m].found) continue;
      centres_in_world[m] += start_poses[k] * detections[k][m].centre_in_kinect;
      ++observers;
      SphereTerm term;
      term.kinect = static_cast<int>(k);
      term.position = static_cast<int>(m);
      term.centre_in_kinect = detections[k][m].centre_in_kinect;
      term.sqrt_information = CentreSqrtInformation(detections[k][m], options);
      sphere_terms.push_back(term);
    }
    centres_in_world[m] /= observers;
  }
  std::vector<PoseBlocks> poses;
  for (const Rigid3& pose : start_poses) poses.emplace_back(pose);
  ceres::Problem problem_a;
  AddSphereTerms(sphere_terms, options.huber_scale_sigmas, &poses, &centres_in_world, &problem_a);
  for (size_t k = 0; k < kinects; ++k) {
    problem_a.SetManifold(poses[k].rotation_xyzw, new ceres::EigenQuaternionManifold);
  }
  problem_a.SetParameterBlockConstant(poses[0].rotation_xyzw);  // the gauge (see 2.)
  problem_a.SetParameterBlockConstant(poses[0].translation);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem_a, &summary);
  report.solver_summary = summary.BriefReport();
  if (!summary.IsSolutionUsable()) throw Error("calibrate: Ceres failed: " + summary.BriefReport());

  CalibrationResult result;
  result.calibration = initial;
  std::vector<Rigid3> refined_poses;
  for (size_t k = 0; k < kinects; ++k) {
    refined_poses.push_back(poses[k].ToRigid3());
    result.calibration.kinects[k].world_from_kinect = refined_poses[k];
  }
  result.stage_a_calibration = result.calibration;

  // 4. Stage B (optional), from stage A's poses and centres, with stage A's terms kept.
  if (options.stage_b) {
    std::vector<Intrinsics> intrinsics;
    for (const auto& kinect : initial.kinects) intrinsics.push_back(kinect.intrinsics);
    report.stage_b =
        RefineOnScene(scene, intrinsics, options, sphere_terms, &centres_in_world, &refined_poses);
    for (size_t k = 0; k < kinects; ++k)
      result.calibration.kinects[k].world_from_kinect = refined_poses[k];
  }
  for (size_t k = 0; k < kinects; ++k) {
    report.kinects[k].correction = PoseDifferenceOf(refined_poses[k], initial_poses[k]);
  }
  CentreDisagreement(detections, position_used, refined_poses, &report.rms_after_mm,
                     &rms_per_kinect);
  for (size_t k = 0; k < kinects; ++k) report.kinects[k].rms_after_mm = rms_per_kinect[k];
  std::ostringstream provenance;
  provenance << "cylhon calibrate stage A: sphere centres at " << report.positions_used << " of "
             << report.positions << " positions, radius " << report.sphere_radius_m << " m, Huber "
             << options.huber_scale_sigmas << " sigmas; gauge: " << report.gauge << "; centre rms "
             << report.rms_before_mm << " -> " << report.rms_after_mm << " mm";
  if (report.stage_b) {
    provenance << "; stage B: " << report.stage_b->matches << " point-to-plane matches over "
               << report.stage_b->captures << " captures, rms " << report.stage_b->rms_before_mm
               << " -> " << report.stage_b->rms_after_mm << " mm";
  }
  provenance << "; from initial: " << initial.provenance;
  result.calibration.provenance = provenance.str();
  result.report = report;
  return result;
}

}  // namespace cylhon
