// cylhon calibrate --recording DIR [--out FILE]: Ceres refinement of every Kinect's
// world_from_kinect from the calibration-target session (calib/calibrate.h). Owns [calibrate].
#include <cstdio>
#include <filesystem>

#include "calib/calibrate.h"
#include "calib/calibration_target.h"
#include "cli/command.h"
#include "core/log.h"
#include "core/version.h"
#include "io/calibration_file.h"

namespace cylhon::cli {
namespace {

int RunCalibrate(const CommandContext& context) {
  const std::string recording = RequiredArg(context, "recording");
  std::string out_path = recording + "/calibration.yml";
  if (context.args.count("out") && !context.args["out"].as<std::string>().empty()) {
    out_path = context.args["out"].as<std::string>();
  }
  const CalibrateOptions options = CalibrateOptionsBinding().Parse(context.config);

  // Everything is read and computed before anything is written: an error leaves no output behind.
  Calibration initial;
  const std::vector<KinectTargetFrames> frames = ReadCalibrationTarget(recording, &initial);
  spdlog::info("calibrate: {} Kinects, {} target frames each, from {}", frames.size(),
               frames.front().depth_mm.size(), recording);
  if (!options.refine) {
    initial.provenance += "; not refined ([calibrate] refine = false)";
    WriteCalibration(out_path, initial);
    std::printf("[calibrate] refine = false: wrote the initial calibration to %s\n", out_path.c_str());
    return 0;
  }
  std::vector<SceneCapture> scene;
  if (options.stage_b) {
    scene = ReadSceneCaptures(recording, initial, options.stage_b_captures);
    spdlog::info("calibrate: stage B on the first frame of {} sessions", scene.size());
  }
  CalibrationResult result =
      Calibrate(frames, initial, options, static_cast<uint64_t>(context.run.seed), scene);
  // ground_truth.yml (simulator only) serves the report alone, never the estimate.
  const std::string truth_path = GroundTruthPath(recording);
  if (std::filesystem::is_regular_file(truth_path)) {
    const Calibration truth = ReadCalibration(truth_path);
    CheckKinectCount(truth, static_cast<int>(initial.kinects.size()), truth_path);
    AddGroundTruth(result.calibration, truth, &result.report, &result.stage_a_calibration);
  }
  result.calibration.provenance = std::string("cylhon ") + Version() + " (commit " + GitCommit() +
                                  ") " + result.calibration.provenance + "; [calibrate] " +
                                  CalibrateOptionsBinding().Format(options);
  WriteCalibration(out_path, result.calibration);
  std::fputs(result.report.ToText().c_str(), stdout);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"calibrate",
                     "refine every Kinect's extrinsics with Ceres (calibration.yml)",
                     "cylhon calibrate --recording DIR [--out FILE]",
                     [](po::options_description& options) {
                       options.add_options()("recording", po::value<std::string>(),
                                             "the recording folder (DESIGN 4.3)")(
                           "out", po::value<std::string>(),
                           "refined calibration (default: DIR/calibration.yml)");
                     },
                     {},
                     false,
                     RunCalibrate}) &&
    RegisterSection(CalibrateOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
