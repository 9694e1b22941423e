#include "detect/import.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "core/version.h"
#include "cpc/stages.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// Removes the temporary folder unless the import reached the final rename.
struct TempFolder {
  std::string path;
  bool committed = false;
  ~TempFolder() {
    if (committed) return;
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

std::string Extension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

std::string KinectFlag(size_t k) { return "--kinect" + std::to_string(k + 1); }

// A PCD frame as the pipeline reads it: organized, camera frame, depth range applied.
OrganizedView ReadFrame(const std::string& path, const ReconstructOptions& options) {
  OrganizedView view = ReadPcdView(path);
  for (auto& point : view.points_in_camera) {
    if (!(point.z() >= options.min_depth_m && point.z() <= options.max_depth_m)) {
      point.setConstant(NAN);
    }
  }
  return view;
}

// One Kinect's input, validated: frame count, image size, intrinsics when they can be told.
struct KinectInput {
  bool oni = false;
  int frames = 0;
  int width = 0;
  int height = 0;
  int fps = 30;
  Intrinsics intrinsics;     // ONI: from the stream's field of view; PCD: fitted to frame 0
  OrganizedView first_view;  // frame 0 (for the floor estimate)
};

KinectInput ReadKinect(const std::vector<std::string>& files, size_t k,
                       const ReconstructOptions& options) {
  KinectInput input;
  if (files.empty()) throw UsageError("cylhon import: " + KinectFlag(k) + " names no file");
  for (const std::string& file : files) {
    const std::string extension = Extension(file);
    if (extension != ".oni" && extension != ".pcd") {
      throw Error(file + ": not an .oni or .pcd file (" + KinectFlag(k) + ")");
    }
    if (!fs::is_regular_file(file)) throw Error(file + ": cannot open (" + KinectFlag(k) + ")");
  }
  input.oni = Extension(files[0]) == ".oni";
  if (input.oni) {
    if (files.size() != 1) {
      throw Error(files[1] + ": " + KinectFlag(k) +
                  " takes one .oni file (or .pcd files, one per frame)");
    }
    OniStreamInfo stream;
    std::vector<OniFrame> frames = ReadOni(files[0], &stream);
    input.frames = static_cast<int>(frames.size());
    input.width = stream.width;
    input.height = stream.height;
    input.fps = stream.fps;
    Intrinsics& K = input.intrinsics;
    K.width = stream.width;
    K.height = stream.height;
    K.fx = stream.width / (2.0 * std::tan(stream.horizontal_fov_rad / 2.0));
    K.fy = stream.height / (2.0 * std::tan(stream.vertical_fov_rad / 2.0));
    K.cx = (stream.width - 1) / 2.0;
    K.cy = (stream.height - 1) / 2.0;
    DepthImage depth;
    depth.width = stream.width;
    depth.height = stream.height;
    depth.depth_mm = std::move(frames[0].depth_mm);
    input.first_view = BackProjectDepth(depth, K, options.min_depth_m, options.max_depth_m);
    return input;
  }
  for (size_t f = 0; f < files.size(); ++f) {
    if (Extension(files[f]) != ".pcd") {
      throw Error(files[f] + ": " + KinectFlag(k) + " mixes .pcd frames with another file type");
    }
    OrganizedView view = ReadFrame(files[f], options);
    if (f == 0) {
      input.width = view.width;
      input.height = view.height;
      input.intrinsics = FitIntrinsics(view, files[f]);
      input.first_view = std::move(view);
    } else if (view.width != input.width || view.height != input.height) {
      throw Error(files[f] + ": cloud is " + std::to_string(view.width) + "x" +
                  std::to_string(view.height) + " but " + files[0] + " is " +
                  std::to_string(input.width) + "x" + std::to_string(input.height));
    }
  }
  input.frames = static_cast<int>(files.size());
  return input;
}

// Least squares of a = s * t + o over the pairs (t, a).
bool FitLine(const std::vector<double>& t, const std::vector<double>& a, double* s, double* o,
             double* rms) {
  const double n = static_cast<double>(t.size());
  if (t.size() < 100) return false;
  double st = 0, sa = 0, stt = 0, sta = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sa += a[i];
    stt += t[i] * t[i];
    sta += t[i] * a[i];
  }
  const double det = n * stt - st * st;
  if (!(std::abs(det) > 1e-12 * n * n)) return false;
  *s = (n * sta - st * sa) / det;
  *o = (sa - *s * st) / n;
  double squared = 0;
  for (size_t i = 0; i < t.size(); ++i) squared += std::pow(*s * t[i] + *o - a[i], 2);
  *rms = std::sqrt(squared / n);
  return true;
}

}  // namespace

Intrinsics FitIntrinsics(const OrganizedView& view, const std::string& name) {
  std::vector<double> tx, u, ty, v;
  for (int row = 0; row < view.height; row += 2) {
    for (int column = 0; column < view.width; column += 2) {
      const Eigen::Vector3f& point = view.points_in_camera[size_t(row) * view.width + column];
      if (!point.allFinite() || !(point.z() > 0)) continue;
      tx.push_back(point.x() / point.z());
      u.push_back(column);
      ty.push_back(point.y() / point.z());
      v.push_back(row);
    }
  }
  Intrinsics K;
  K.width = view.width;
  K.height = view.height;
  double rms_u = 0, rms_v = 0;
  if (!FitLine(tx, u, &K.fx, &K.cx, &rms_u) || !FitLine(ty, v, &K.fy, &K.cy, &rms_v)) {
    throw Error(name +
                ": too few finite points to tell the camera's intrinsics (give --calibration)");
  }
  // Kinect PCDs store rounded depth; a pin-hole camera's cloud fits within a pixel or two.
  if (rms_u > 2.0 || rms_v > 2.0 || !(K.fx > 0) || !(K.fy > 0)) {
    throw Error(name + ": the organized cloud is not one pin-hole camera's (fit residual " +
                std::to_string(rms_u) + " / " + std::to_string(rms_v) + " px; give --calibration)");
  }
  return K;
}

ImportSummary ImportRecording(const ImportInputs& inputs, const std::string& out_dir,
                              const ReconstructOptions& options) {
  if (inputs.kinect_files.empty())
    throw UsageError("cylhon import: --kinect1 FILES... is required");
  if (!inputs.calibration_path.empty() && inputs.estimate_floor) {
    throw UsageError("cylhon import: give --calibration FILE or --estimate-floor, not both");
  }
  if (fs::exists(out_dir)) throw Error(out_dir + ": already exists (import writes a new folder)");
  const size_t kinects = inputs.kinect_files.size();
  if (inputs.calibration_path.empty() && !inputs.estimate_floor) {
    throw Error("cylhon import: no calibration: give --calibration FILE" +
                std::string(kinects == 1 ? " or --estimate-floor (one Kinect)" : ""));
  }
  if (inputs.estimate_floor && kinects != 1) {
    throw Error("cylhon import: --estimate-floor is for one Kinect; " + std::to_string(kinects) +
                " Kinects need --calibration FILE");
  }
  if (inputs.session.empty() || inputs.session.find_first_of("/,\\ ") != std::string::npos) {
    throw UsageError("cylhon import: --session '" + inputs.session +
                     "' must be a plain folder name");
  }

  // Everything is read and checked before anything is written.
  std::vector<KinectInput> read;
  for (size_t k = 0; k < kinects; ++k) {
    read.push_back(ReadKinect(inputs.kinect_files[k], k, options));
    const auto& files = inputs.kinect_files[k];
    if (read[k].oni != read[0].oni) {
      throw Error(files[0] + ": " + KinectFlag(k) + " is " + (read[k].oni ? "ONI" : "PCD") +
                  " but --kinect1 is " + (read[0].oni ? "ONI" : "PCD") + " (all Kinects alike)");
    }
    if (read[k].frames != read[0].frames) {
      throw Error(files.back() + ": " + KinectFlag(k) + " has " + std::to_string(read[k].frames) +
                  " frames but --kinect1 has " + std::to_string(read[0].frames));
    }
  }

  ImportSummary summary;
  summary.kinects = static_cast<int>(kinects);
  summary.frames = read[0].frames;
  summary.oni = read[0].oni;
  Calibration calibration;
  if (!inputs.calibration_path.empty()) {
    calibration = ReadCalibration(inputs.calibration_path);
    CheckKinectCount(calibration, static_cast<int>(kinects), inputs.calibration_path);
    for (size_t k = 0; k < kinects; ++k) {
      const Intrinsics& K = calibration.kinects[k].intrinsics;
      if (K.width != read[k].width || K.height != read[k].height) {
        throw Error(inputs.calibration_path + ": kinect" + std::to_string(k + 1) + " is " +
                    std::to_string(K.width) + "x" + std::to_string(K.height) + " but " +
                    inputs.kinect_files[k][0] + " is " + std::to_string(read[k].width) + "x" +
                    std::to_string(read[k].height));
      }
    }
    summary.calibration = inputs.calibration_path;
  } else {
    // One Kinect: the world is the floor found in frame 0 (z = 0 on it, z up, the camera above the
    // origin), as the reconstruction's estimate_floor does per frame.
    std::vector<Eigen::Vector3f> points;
    for (const auto& point : Subsample(read[0].first_view, 2).points_in_camera) {
      if (point.allFinite()) points.push_back(point);
    }
    if (points.size() < 3) {
      throw Error(inputs.kinect_files[0][0] + ": frame 0 has no depth to find the floor in");
    }
    KinectCalibration kinect;
    kinect.intrinsics = read[0].intrinsics;
    try {
      kinect.world_from_kinect = EstimateFloorAlignment(points, Eigen::Vector3d(0, -1, 0),
                                                        Eigen::Vector3d::Zero(), options);
    } catch (const Error& error) {
      throw Error(inputs.kinect_files[0][0] + ": --estimate-floor: " + error.what());
    }
    calibration.kinects.push_back(kinect);
    summary.camera_height_m = (kinect.world_from_kinect * Eigen::Vector3d::Zero()).z();
    summary.calibration = "the floor estimated in frame 0 of " + inputs.kinect_files[0][0];
  }
  calibration.provenance = std::string("cylhon import ") + Version() + " (commit " + GitCommit() +
                           "): " + summary.calibration;

  RecordingInfo info;
  info.kinect_count = static_cast<int>(kinects);
  info.width = read[0].width;
  info.height = read[0].height;
  info.fps = read[0].fps;
  info.has_oni = summary.oni;
  info.has_pcd = !summary.oni;
  info.sessions = {inputs.session};
  info.has_calibration_target = false;
  info.provenance = std::string("cylhon import ") + Version() + " (commit " + GitCommit() + "), " +
                    std::to_string(kinects) + " Kinect(s), " + std::to_string(summary.frames) +
                    " frames from " + (summary.oni ? "ONI" : "PCD") +
                    ", calibration: " + summary.calibration;

  const fs::path final_path = fs::path(out_dir);
  if (final_path.has_parent_path()) fs::create_directories(final_path.parent_path());
  TempFolder temp{out_dir + ".tmp." + std::to_string(getpid())};
  fs::remove_all(temp.path);
  fs::create_directories(temp.path + "/sessions/" + inputs.session);
  WriteRecordingInfo(temp.path, info);
  WriteCalibration(temp.path + "/calibration_initial.yml", calibration);
  for (size_t k = 0; k < kinects; ++k) {
    const auto& files = inputs.kinect_files[k];
    for (size_t f = 0; f < files.size(); ++f) {
      const std::string target =
          summary.oni ? SessionOniPath(temp.path, inputs.session, static_cast<int>(k) + 1)
                      : SessionPcdPath(temp.path, inputs.session, static_cast<int>(k) + 1,
                                       static_cast<int>(f));
      std::error_code error;
      fs::copy_file(files[f], target, error);
      if (error) throw Error(files[f] + ": cannot copy into " + out_dir + ": " + error.message());
    }
  }
  std::error_code error;
  fs::rename(temp.path, out_dir, error);
  if (error)
    throw Error(out_dir + ": cannot rename the imported folder into place: " + error.message());
  temp.committed = true;
  return summary;
}

}  // namespace cylhon
