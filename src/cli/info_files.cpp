#include "cli/info_files.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "classify/model_descriptors.h"
#include "classify/svm_model.h"
#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"
#include "io/calibration_file.h"
#include "io/pcd.h"

namespace cylhon::cli {
namespace {

namespace fs = std::filesystem;

void InfoOni(const std::string& path) {
  const oni::Container container = ValidateOniFile(path);
  std::printf("%s: ONI recording, %zu stream%s%s\n", path.c_str(), container.nodes.size(),
              container.nodes.size() == 1 ? "" : "s",
              container.has_end_record ? "" : " (no end record)");
  for (const oni::ContainerNode& node : container.nodes) {
    int width = 0, height = 0, fps = 0;
    const bool has_mode = node.MapOutputMode(&width, &height, &fps);
    const char* type = node.node_type == uint32_t(oni::NodeType::kDepth)   ? "depth"
                       : node.node_type == uint32_t(oni::NodeType::kImage) ? "image"
                                                                           : "other";
    std::printf("  %-8s %-6s %s, %zu frames", node.name.c_str(), type,
                oni::CodecName(node.codec).c_str(), node.frames.size());
    if (has_mode) std::printf(", %dx%d @ %d fps", width, height, fps);
    std::printf(", last timestamp %.3f s\n", double(node.max_timestamp_us) * 1e-6);
  }
}

// Read as reconstruct reads a recording's PCD: organized, at least one finite point.
void InfoPcd(const std::string& path) {
  const OrganizedCloud cloud = ReadOrganizedPcd(path);
  size_t finite = 0;
  float nearest = INFINITY, farthest = 0.0f;
  for (const Eigen::Vector3f& point : cloud.points_in_camera) {
    if (!point.allFinite()) continue;
    ++finite;
    nearest = std::min(nearest, point.z());
    farthest = std::max(farthest, point.z());
  }
  std::printf("%s: organized cloud %dx%d, %zu points with depth (%.1f %%), z %.3f to %.3f m, %s\n",
              path.c_str(), cloud.width, cloud.height, finite,
              100.0 * double(finite) / double(cloud.size()), nearest, farthest,
              cloud.rgb.empty() ? "no colour" : "RGB");
}

void InfoCalibration(const std::string& path) {
  const Calibration calibration = ReadCalibration(path);
  std::printf("%s: calibration, %zu Kinects\n", path.c_str(), calibration.kinects.size());
  if (!calibration.provenance.empty()) {
    std::string first_line = calibration.provenance.substr(0, calibration.provenance.find('\n'));
    if (first_line.size() > 160) first_line = first_line.substr(0, 157) + "...";
    std::printf("  provenance: %s\n", first_line.c_str());
  }
  for (size_t i = 0; i < calibration.kinects.size(); ++i) {
    const KinectCalibration& kinect = calibration.kinects[i];
    const Eigen::Vector3d& position = kinect.world_from_kinect.translation;
    std::printf("  kinect%zu  %dx%d  fx %.2f fy %.2f  cx %.2f cy %.2f  at (%.3f, %.3f, %.3f) m\n",
                i + 1, kinect.intrinsics.width, kinect.intrinsics.height, kinect.intrinsics.fx,
                kinect.intrinsics.fy, kinect.intrinsics.cx, kinect.intrinsics.cy, position.x(),
                position.y(), position.z());
  }
}

// Validated against every section cylhon knows, as a subcommand validates its --config.
void InfoConfig(const std::string& path) {
  const Config config = Config::Load(path);
  config.Validate(FullSchema());
  size_t keys = 0;
  for (const auto& [section, values] : config.sections()) keys += values.size();
  std::printf("%s: valid config, %zu sections, %zu keys set (every other key keeps its default)\n",
              path.c_str(), config.sections().size(), keys);
  for (const auto& [section, values] : config.sections()) {
    for (const auto& [key, value] : values) {
      std::printf("  %s.%s = %s\n", section.c_str(), key.c_str(), value.text.c_str());
    }
  }
}

void InfoModel(const std::string& path) {
  const SvmModel model = SvmModel::Load(path);
  std::printf("%s: libsvm model, %d support vectors, largest feature index %d, %s\n", path.c_str(),
              model.support_vectors(), model.max_feature_index(),
              model.has_probability() ? "probability model" : "no probability model");
  const std::string layout_path = ModelLayoutPath(path);
  if (!fs::exists(layout_path)) {
    std::printf("  no %s: not written by cylhon train (evaluate checks only the dimension)\n",
                layout_path.c_str());
    return;
  }
  std::printf("  trained on this descriptor layout (%s):\n", layout_path.c_str());
  for (const auto& [key, value] : ParseModelLayout(ReadTextFile(layout_path), layout_path)) {
    std::printf("    %s = %s\n", key.c_str(), value.c_str());
  }
}

}  // namespace

oni::Container ValidateOniFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  oni::Container container = oni::ParseContainer(in, fs::file_size(path), path);
  in.clear();
  oni::ValidateDepthStream(container, in, path);
  return container;
}

bool InfoSingleFile(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".oni") {
    InfoOni(path);
  } else if (extension == ".pcd") {
    InfoPcd(path);
  } else if (extension == ".yml" || extension == ".yaml") {
    InfoCalibration(path);
  } else if (extension == ".ini") {
    InfoConfig(path);
  } else if (extension == ".svm" || (path.size() > 7 && path.substr(path.size() - 7) == ".svm.xz")) {
    InfoModel(path);
  } else {
    return false;
  }
  return true;
}

}  // namespace cylhon::cli
