// cylhon import --out DIR --kinect1 FILES... [--kinect2 FILES...] ... [--calibration FILE |
// --estimate-floor]: a recording folder (io/recording.h) from a user's own captures
// (detect/import.h). Reads [reconstruct] for the depth range and the floor estimate's thresholds.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/error.h"
#include "detect/import.h"

namespace cylhon::cli {
namespace {

constexpr int kMaxKinects = 8;

int RunImport(const CommandContext& context) {
  const std::string out_dir = RequiredArg(context, "out");
  ImportInputs inputs;
  for (int k = 1; k <= kMaxKinects; ++k) {
    const std::string flag = "kinect" + std::to_string(k);
    if (!context.args.count(flag)) {
      for (int later = k + 1; later <= kMaxKinects; ++later) {
        if (context.args.count("kinect" + std::to_string(later))) {
          throw UsageError("cylhon import: --kinect" + std::to_string(later) + " given without --" +
                           flag + " (number the Kinects from 1)");
        }
      }
      break;
    }
    inputs.kinect_files.push_back(context.args[flag].as<std::vector<std::string>>());
  }
  if (context.args.count("calibration")) {
    inputs.calibration_path = context.args["calibration"].as<std::string>();
  }
  inputs.estimate_floor = context.args.count("estimate-floor") > 0;
  inputs.session = context.args["session"].as<std::string>();
  const ReconstructOptions options = ReconstructOptionsBinding().Parse(context.config);
  const ImportSummary summary = ImportRecording(inputs, out_dir, options);
  std::printf("imported %d Kinect(s) x %d frames (%s) -> %s; calibration: %s", summary.kinects,
              summary.frames, summary.oni ? "ONI" : "PCD", out_dir.c_str(),
              summary.calibration.c_str());
  if (inputs.estimate_floor) std::printf(" (camera %.3f m above it)", summary.camera_height_m);
  std::printf("\n");
  return 0;
}

const bool kRegistered = RegisterCommand(
    {"import",
     "a recording folder from your own captures (ONI or PCD per Kinect, no labels needed)",
     "cylhon import --out DIR --kinect1 FILES... [--kinect2 FILES...] ... "
     "[--calibration FILE | --estimate-floor] [--session NAME]\n\n"
     "Per Kinect either one .oni file or .pcd files (organized clouds in the camera frame, one "
     "per\n"
     "frame, in the order given); every Kinect must have as many frames. The calibration is a "
     "YAML\n"
     "with one node kinect<i> per Kinect (K, width, height, world_from_kinect: the world has the\n"
     "floor at z = 0, z up); with one Kinect and no calibration, --estimate-floor finds the floor "
     "in\n"
     "frame 0 (the largest plane within reconstruct.floor_max_tilt_deg of the camera's -y) and "
     "the\n"
     "intrinsics come from the ONI's field of view or are fitted to the PCD's organized points.\n"
     "Then: cylhon detect --recording DIR --out detections.csv (the shipped model for its Kinect "
     "count, or --model M)",
     [](po::options_description& options) {
       options.add_options()("out", po::value<std::string>(),
                             "the recording folder to create (must not exist)");
       for (int k = 1; k <= kMaxKinects; ++k) {
         const std::string name = "kinect" + std::to_string(k);  // copied by program_options
         options.add_options()(name.c_str(), po::value<std::vector<std::string>>()->multitoken(),
                               k == 1 ? "Kinect 1's files: one .oni, or .pcd frames in order"
                                      : "the same for the next Kinect");
       }
       options.add_options()("calibration", po::value<std::string>(),
                             "calibration YAML with one node per Kinect")(
           "estimate-floor",
           "one Kinect without a calibration: the world is the floor found in frame 0")(
           "session", po::value<std::string>()->default_value("capture"),
           "the session's folder name under sessions/");
     },
     {},
     false,
     RunImport});

}  // namespace
}  // namespace cylhon::cli
