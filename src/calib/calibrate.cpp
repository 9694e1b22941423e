#include "calib/calibrate.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <cmath>
#include <sstream>

#include "calib/floor_plane.h"
#include "calib/sphere_centre_cost.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

PoseDifference Difference(const Rigid3& first, const Rigid3& second) {
  return {RotationDifferenceDeg(first, second), (first.translation - second.translation).norm() * 1e3};
}

// One Kinect's pose as Ceres parameter blocks.
struct PoseBlocks {
  double rotation_xyzw[4];
  double translation[3];
  explicit PoseBlocks(const Rigid3& pose) {
    const Eigen::Quaterniond q = pose.rotation.normalized();
    rotation_xyzw[0] = q.x();
    rotation_xyzw[1] = q.y();
    rotation_xyzw[2] = q.z();
    rotation_xyzw[3] = q.w();
    for (int i = 0; i < 3; ++i) translation[i] = pose.translation[i];
  }
  Rigid3 ToRigid3() const {
    return Rigid3(Eigen::Quaterniond(rotation_xyzw[3], rotation_xyzw[0], rotation_xyzw[1], rotation_xyzw[2]),
                  Eigen::Vector3d(translation[0], translation[1], translation[2]));
  }
};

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

void CheckInput(const std::vector<KinectTargetFrames>& frames_per_kinect, const Calibration& initial) {
  if (frames_per_kinect.empty()) throw Error("calibrate: no Kinect frames given");
  if (frames_per_kinect.size() != initial.kinects.size()) {
    throw Error(frames_per_kinect.front().source + ": the recording has " +
                std::to_string(frames_per_kinect.size()) + " Kinects but the initial calibration names " +
                std::to_string(initial.kinects.size()) + " (expected the same count)");
  }
  const size_t positions = frames_per_kinect.front().depth_mm.size();
  for (size_t k = 0; k < frames_per_kinect.size(); ++k) {
    const KinectTargetFrames& frames = frames_per_kinect[k];
    if (frames.depth_mm.empty()) throw Error(frames.source + ": no calibration-target frames");
    if (frames.depth_mm.size() != positions) {
      throw Error(frames.source + ": holds " + std::to_string(frames.depth_mm.size()) + " frames but " +
                  frames_per_kinect.front().source + " holds " + std::to_string(positions) +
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
      for (size_t k = 0; k < kinects; ++k) touches = touches || (reached[k] && detections[k][m].found);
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

SphereDetectorOptions CalibrateOptions::Detector() const {
  SphereDetectorOptions detector;
  detector.radius_m = sphere_radius_m;
  detector.refine_radius = refine_radius;
  detector.ransac_iterations = ransac_iterations;
  detector.inlier_threshold_m = inlier_threshold_m;
  detector.inlier_noise_sigmas = inlier_noise_sigmas;
  detector.min_coverage = min_coverage;
  detector.pixel_stride = pixel_stride;
  detector.min_depth_m = min_depth_m;
  detector.max_depth_m = max_depth_m;
  return detector;
}

std::string CalibrateOptions::Check() const {
  if (stage_b) {
    return "stage_b = true: stage B (point-to-plane refinement between overlapping views) is not built "
           "yet (issue 4); set stage_b = false";
  }
  if (!(min_depth_m < max_depth_m)) return "min_depth_m must be below max_depth_m";
  const std::string detector = Detector().Check();
  return detector.empty() ? "" : "detector: " + detector;
}

const OptionsBinding<CalibrateOptions>& CalibrateOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<CalibrateOptions>(
        "calibrate", "Ceres refinement of world_from_kinect from the sphere target (cylhon calibrate)");
    using O = CalibrateOptions;
    b->Real("sphere_radius_m", &O::sphere_radius_m, 0.02, 1.0, "the calibration sphere's radius (m)")
        .Flag("refine_radius", &O::refine_radius, "estimate the radius per frame instead of trusting it")
        .Int("ransac_iterations", &O::ransac_iterations, 1, 100000, "sphere hypotheses per frame")
        .Real("inlier_threshold_m", &O::inlier_threshold_m, 1e-4, 0.2,
              "sphere surface inlier distance, at least (m)")
        .Real("inlier_noise_sigmas", &O::inlier_noise_sigmas, 0, 20,
              "inlier distance in Kinect depth-noise sigmas (sigma_z = 1.425e-3 z^2)")
        .Real("min_coverage", &O::min_coverage, 0, 1, "inliers / silhouette pixels to accept a sphere")
        .Int("pixel_stride", &O::pixel_stride, 1, 16, "the detector uses every n-th pixel")
        .Real("min_depth_m", &O::min_depth_m, 0, 20, "readings nearer are ignored (m)")
        .Real("max_depth_m", &O::max_depth_m, 0.1, 20, "readings farther are ignored (m)")
        .Real("huber_scale_m", &O::huber_scale_m, 1e-5, 1.0, "Huber loss scale of the centre residuals (m)")
        .Int("max_iterations", &O::max_iterations, 1, 10000, "Ceres iterations")
        .Int("min_positions", &O::min_positions, 3, 10000,
             "each Kinect must see this many positions another Kinect also saw")
        .Flag("floor_from_kinect1", &O::floor_from_kinect1,
              "level the world on the floor Kinect 1 sees (else Kinect 1's initial pose is the world)")
        .Real("floor_max_tilt_deg", &O::floor_max_tilt_deg, 0, 45,
              "floor normal within this of Kinect 1's initial up (deg)")
        .Flag("stage_b", &O::stage_b, "point-to-plane refinement on the scene (not built yet: false)")
        .Check([](const O& options) { return options.Check(); });
    return b;
  }();
  return *binding;
}

CalibrationResult Calibrate(const std::vector<KinectTargetFrames>& frames_per_kinect,
                            const Calibration& initial, const CalibrateOptions& options, uint64_t seed) {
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
      const std::string frame_id = "calibration_target/kinect" + std::to_string(k + 1) + "/" + std::to_string(m);
      detections[k].push_back(DetectSphere(frames_per_kinect[k].depth_mm[m], initial.kinects[k].intrinsics,
                                           detector, SeedFor(seed, frame_id), backgrounds[k]));
      const SphereDetection& found = detections[k].back();
      if (found.found) {
        ++report.kinects[k].detections;
        spdlog::debug("{} frame {}: sphere at ({:.4f}, {:.4f}, {:.4f}) m, {} inliers, rms {:.2f} mm",
                      frames_per_kinect[k].source, m, found.centre_in_kinect.x(), found.centre_in_kinect.y(),
                      found.centre_in_kinect.z(), found.inlier_count, found.rms_m * 1e3);
      } else {
        spdlog::debug("{} frame {}: no sphere ({})", frames_per_kinect[k].source, m, found.reason);
      }
    }
    if (report.kinects[k].detections == 0) {
      throw Error(frames_per_kinect[k].source + ": the sphere (radius " +
                  std::to_string(options.sphere_radius_m) + " m) was found in none of its " +
                  std::to_string(positions) + " frames (first: " + detections[k].front().reason + ")");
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
    const FloorFit floor = FitFloor(floor_depth, initial.kinects[0].intrinsics,
                                    initial.kinects[0].world_from_kinect, floor_options,
                                    SeedFor(seed, "calibration_target/kinect1/floor"));
    if (floor.found) {
      new_world_from_world = LevelWorldOnFloor(floor, initial.kinects[0].world_from_kinect);
      std::ostringstream gauge;
      gauge.precision(3);
      gauge << std::fixed << "kinect1 held constant after levelling the world on the floor kinect1 sees ("
            << floor.inlier_count << " points, rms " << floor.rms_m * 1e3 << " mm; tilt "
            << 2.0 * std::acos(std::min(1.0, std::abs(new_world_from_world.rotation.w()))) * 180.0 / kPi
            << " deg, shift " << new_world_from_world.translation.z() * 1e3 << " mm)";
      report.gauge = gauge.str();
    } else {
      spdlog::warn("{}: no floor found; the world is kinect1's initial pose", frames_per_kinect[0].source);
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
  CentreDisagreement(detections, position_used, start_poses, &report.rms_before_mm, &rms_per_kinect);
  for (size_t k = 0; k < kinects; ++k) report.kinects[k].rms_before_mm = rms_per_kinect[k];

  std::vector<PoseBlocks> poses;
  for (const Rigid3& pose : start_poses) poses.emplace_back(pose);
  std::vector<Eigen::Vector3d> centres_in_world(positions, Eigen::Vector3d::Zero());
  ceres::Problem problem_a;
  for (size_t m = 0; m < positions; ++m) {
    if (!position_used[m]) continue;
    int observers = 0;
    for (size_t k = 0; k < kinects; ++k) {
      if (!detections[k][m].found) continue;
      centres_in_world[m] += start_poses[k] * detections[k][m].centre_in_kinect;
      ++observers;
    }
    centres_in_world[m] /= observers;
    for (size_t k = 0; k < kinects; ++k) {
      if (!detections[k][m].found) continue;
      problem_a.AddResidualBlock(SphereCentreCost::Create(detections[k][m].centre_in_kinect),
                                 new ceres::HuberLoss(options.huber_scale_m), poses[k].rotation_xyzw,
                                 poses[k].translation, centres_in_world[m].data());
    }
  }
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
    report.kinects[k].correction = Difference(refined_poses[k], initial_poses[k]);
  }
  CentreDisagreement(detections, position_used, refined_poses, &report.rms_after_mm, &rms_per_kinect);
  for (size_t k = 0; k < kinects; ++k) report.kinects[k].rms_after_mm = rms_per_kinect[k];
  std::ostringstream provenance;
  provenance << "cylhon calibrate stage A: sphere centres at " << report.positions_used << " of "
             << report.positions << " positions, radius " << options.sphere_radius_m << " m, Huber "
             << options.huber_scale_m << " m; gauge: " << report.gauge << "; centre rms "
             << report.rms_before_mm << " -> " << report.rms_after_mm << " mm; from initial: "
             << initial.provenance;
  result.calibration.provenance = provenance.str();
  result.report = report;
  return result;
}

std::vector<PoseDifference> GaugeFreeErrors(const Calibration& estimate, const Calibration& truth) {
  CYLHON_CHECK(estimate.kinects.size() == truth.kinects.size() && !truth.kinects.empty());
  const Rigid3 estimate_kinect1_from_world = estimate.kinects[0].world_from_kinect.Inverse();
  const Rigid3 truth_kinect1_from_world = truth.kinects[0].world_from_kinect.Inverse();
  std::vector<PoseDifference> errors;
  for (size_t k = 0; k < truth.kinects.size(); ++k) {
    errors.push_back(Difference(estimate_kinect1_from_world * estimate.kinects[k].world_from_kinect,
                                truth_kinect1_from_world * truth.kinects[k].world_from_kinect));
  }
  return errors;
}

void AddGroundTruth(const Calibration& estimate, const Calibration& truth, CalibrationReport* report) {
  const std::vector<PoseDifference> errors = GaugeFreeErrors(estimate, truth);
  CYLHON_CHECK(errors.size() == report->kinects.size());
  for (size_t k = 0; k < errors.size(); ++k) {
    report->kinects[k].has_truth = true;
    report->kinects[k].error_vs_truth = errors[k];
  }
}

std::string CalibrationReport::ToText() const {
  std::ostringstream text;
  text.precision(3);
  text << std::fixed;
  text << "calibration: sphere found at " << positions_used << " of " << positions
       << " positions by at least two Kinects\n";
  text << "gauge: " << gauge << "\n";
  text << "centre residual rms: " << rms_before_mm << " mm before, " << rms_after_mm << " mm after\n";
  text << "solver: " << solver_summary << "\n";
  for (size_t k = 0; k < kinects.size(); ++k) {
    const KinectCalibrationReport& kinect = kinects[k];
    text << "kinect" << k + 1 << ": " << kinect.detections << " detections (" << kinect.detections_used
         << " used), rms " << kinect.rms_before_mm << " -> " << kinect.rms_after_mm
         << " mm, correction " << kinect.correction.rotation_deg << " deg " << kinect.correction.translation_mm
         << " mm";
    if (kinect.has_truth) {
      text << ", kinect1_from_kinect" << k + 1 << " error vs truth " << kinect.error_vs_truth.rotation_deg
           << " deg " << kinect.error_vs_truth.translation_mm << " mm";
    }
    text << "\n";
  }
  return text.str();
}

}  // namespace cylhon
