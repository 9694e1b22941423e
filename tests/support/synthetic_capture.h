// Captures of analytic scenes (cpc/synthetic_scene.h) written as a user's own files would be: one
// organized PCD per frame in the camera frame, or one ONI per Kinect; and, for training, a labelled
// recording folder (io/recording.h) of such scenes. Tiny and deterministic (no renderer, no
// assets).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cpc/organized_view.h"
#include "cpc/synthetic_scene.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/pcd.h"
#include "io/recording.h"

namespace cylhon::testing {

/// \brief A room 8 m square with a crude person (a vertical cylinder 0.2 m × 1.7 m) per entry of
/// `people_xy` and a 0.6 × 0.4 × 0.8 m box per entry of `boxes_xy` (their centres on the floor).
inline SyntheticScene PeopleAndBoxes(const std::vector<Eigen::Vector2d>& people_xy,
                                     const std::vector<Eigen::Vector2d>& boxes_xy) {
  SyntheticScene scene = SyntheticScene::Room(4.0);
  for (const auto& xy : people_xy) {
    SyntheticScene::Cylinder person;
    person.center_xy = xy;
    person.radius_m = 0.2;
    person.height_m = 1.7;
    scene.cylinders.push_back(person);
  }
  for (const auto& xy : boxes_xy) {
    SyntheticScene::Box box;
    box.min_corner = Eigen::Vector3d(xy.x() - 0.3, xy.y() - 0.2, 0.0);
    box.max_corner = Eigen::Vector3d(xy.x() + 0.3, xy.y() + 0.2, 0.8);
    scene.boxes.push_back(box);
  }
  return scene;
}

/// \brief `count` Kinects on a 2.5 m circle, 1.5 m up, looking at (0, 0, 0.9).
inline Calibration SceneKinects(int count) {
  return RingOfKinects(count, 2.5, 1.5, Eigen::Vector3d(0, 0, 0.9));
}

/// \brief Kinect `kinect`'s depth image of `scene`.
inline DepthImage Capture(const SyntheticScene& scene, const Calibration& calibration, int kinect) {
  return RenderDepth(scene, calibration.kinects[kinect], 8.0);
}

/// \brief The same as an organized PCD in the camera frame (what PCL's Kinect grabber writes).
inline void WriteCapturePcd(const std::string& path, const SyntheticScene& scene,
                            const Calibration& calibration, int kinect) {
  const DepthImage depth = Capture(scene, calibration, kinect);
  const OrganizedView view = BackProjectDepth(depth, calibration.kinects[kinect].intrinsics);
  OrganizedCloud cloud;
  cloud.width = view.width;
  cloud.height = view.height;
  cloud.points_in_camera = view.points_in_camera;
  for (auto& point : cloud.points_in_camera) {
    if (!(point.z() > 0)) point.setConstant(NAN);
  }
  WriteOrganizedPcd(path, cloud);
}

/// \brief Kinect `kinect`'s frames of `scenes` as one ONI file (depth only).
inline void WriteCaptureOni(const std::string& path, const std::vector<SyntheticScene>& scenes,
                            const Calibration& calibration, int kinect) {
  const Intrinsics& K = calibration.kinects[kinect].intrinsics;
  OniStreamInfo info;
  info.width = K.width;
  info.height = K.height;
  info.horizontal_fov_rad = 2 * std::atan(K.width / (2 * K.fx));
  info.vertical_fov_rad = 2 * std::atan(K.height / (2 * K.fy));
  info.has_color = false;
  std::vector<OniFrame> frames;
  for (size_t f = 0; f < scenes.size(); ++f) {
    OniFrame frame;
    frame.depth_mm = Capture(scenes[f], calibration, kinect).depth_mm;
    frame.timestamp_us = 33333 * f;
    frames.push_back(std::move(frame));
  }
  WriteOni(path, info, frames);
}

/// \brief One scene of a labelled recording: its people and boxes.
struct LabelledScene {
  std::vector<Eigen::Vector2d> people_xy;
  std::vector<Eigen::Vector2d> boxes_xy;
};

/// \brief The training scenes of the small-model tests: one person and one box per frame at ten
/// varied places (the box 1.1 m beside the person, toward the room's centre line).
inline std::vector<LabelledScene> OnePersonOneBoxTrainingScenes() {
  const double people[][2] = {{0.5, -0.6}, {0.3, 0.4},  {0.0, -0.2}, {-0.3, 0.6}, {-0.5, -0.4},
                              {0.6, 0.2},  {-0.1, 0.1}, {0.2, -0.8}, {-0.6, 0.0}, {0.4, 0.7}};
  std::vector<LabelledScene> scenes;
  for (const auto& xy : people) {
    const Eigen::Vector2d person(xy[0], xy[1]);
    scenes.push_back({{person}, {person + Eigen::Vector2d(-0.3, xy[1] < 0 ? 1.1 : -1.1)}});
  }
  return scenes;
}

/// \brief A labelled one-session PCD recording of `scenes` seen by `calibration`'s Kinects (labels:
/// each person "human" facing 0°, each box "object").
inline void WriteLabelledRecording(const std::string& dir, const std::vector<LabelledScene>& scenes,
                                   const Calibration& calibration) {
  std::filesystem::create_directories(dir + "/sessions/s0");
  RecordingInfo info;
  info.kinect_count = static_cast<int>(calibration.kinects.size());
  info.has_oni = false;
  info.has_pcd = true;
  info.has_calibration_target = false;
  info.sessions = {"s0"};
  info.provenance = "tests/support/synthetic_capture.h";
  WriteRecordingInfo(dir, info);
  WriteCalibration(dir + "/calibration_initial.yml", calibration);
  std::vector<FrameLabel> labels;
  for (size_t f = 0; f < scenes.size(); ++f) {
    const SyntheticScene scene = PeopleAndBoxes(scenes[f].people_xy, scenes[f].boxes_xy);
    for (int k = 0; k < info.kinect_count; ++k) {
      WriteCapturePcd(SessionPcdPath(dir, "s0", k + 1, static_cast<int>(f)), scene, calibration, k);
    }
    int id = 0;
    for (const auto& xy : scenes[f].people_xy) {
      labels.push_back({"s0", static_cast<int>(f), "human",
                        "person" + std::to_string(f) + "_" + std::to_string(id++), 0.0, "train",
                        xy.x(), xy.y(), 0.2, 1.7, "standing"});
    }
    for (const auto& xy : scenes[f].boxes_xy) {
      labels.push_back({"s0", static_cast<int>(f), "object",
                        "box" + std::to_string(f) + "_" + std::to_string(id++), NAN, "train",
                        xy.x(), xy.y(), 0.36, 0.8, ""});
    }
  }
  WriteLabels(dir + "/labels.csv", labels);
}

}  // namespace cylhon::testing
