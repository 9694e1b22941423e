// cylhon import's library (detect/import.h) on good inputs: PCD frames of one Kinect with the floor
// estimated, ONI files of two Kinects with a calibration.
#include "detect/import.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "cpc/reconstruct.h"
#include "support/synthetic_capture.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

TEST(Import, PcdFramesOfOneKinectWithTheFloorEstimated) {
  testing::TempDir dir("import_pcd");
  const Calibration scene_kinects = testing::SceneKinects(1);
  ImportInputs inputs;
  inputs.kinect_files.resize(1);
  for (int f = 0; f < 3; ++f) {
    const std::string path = dir.File("capture_" + std::to_string(f) + ".pcd");
    testing::WriteCapturePcd(path, testing::PeopleAndBoxes({{0.3 * f, 0.0}}, {}), scene_kinects, 0);
    inputs.kinect_files[0].push_back(path);
  }
  inputs.estimate_floor = true;
  const std::string out = dir.File("recording");
  const ImportSummary summary = ImportRecording(inputs, out);
  EXPECT_EQ(summary.frames, 3);
  EXPECT_FALSE(summary.oni);
  EXPECT_NEAR(summary.camera_height_m, 1.5, 0.02);  // the Kinect is 1.5 m above the floor

  const RecordingInfo info = ReadRecordingInfo(out);
  EXPECT_EQ(info.kinect_count, 1);
  EXPECT_TRUE(info.has_pcd);
  EXPECT_FALSE(info.has_oni);
  EXPECT_FALSE(fs::exists(out + "/labels.csv"));
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(testing::ReadBytes(SessionPcdPath(out, "capture", 1, f)),
              testing::ReadBytes(inputs.kinect_files[0][f]));
  }
  // The fitted intrinsics are the camera's; the estimated world has the floor at z = 0.
  const Calibration calibration = ReadCalibration(out + "/calibration_initial.yml");
  ASSERT_EQ(calibration.kinects.size(), 1u);
  const Intrinsics& fitted = calibration.kinects[0].intrinsics;
  const Intrinsics& truth = scene_kinects.kinects[0].intrinsics;
  EXPECT_NEAR(fitted.fx, truth.fx, 0.5);
  EXPECT_NEAR(fitted.fy, truth.fy, 0.5);
  EXPECT_NEAR(fitted.cx, truth.cx, 0.5);
  EXPECT_NEAR(fitted.cy, truth.cy, 0.5);
  // A point on the scene's floor maps to z = 0 of the imported world.
  const Eigen::Vector3d floor_point(-1.0, 0.5, 0.0);
  const Eigen::Vector3d in_camera =
      scene_kinects.kinects[0].world_from_kinect.Inverse() * floor_point;
  EXPECT_NEAR((calibration.kinects[0].world_from_kinect * in_camera).z(), 0.0, 0.02);

  // The reconstruction runs on it without labels.csv: every candidate a background remnant.
  const CandidateSet set = Reconstruct(out, calibration, ReconstructOptions());
  int cpc = 0;
  for (const Candidate& candidate : set.candidates) {
    if (candidate.view != -1) continue;
    ++cpc;
    EXPECT_EQ(candidate.label, -1);
  }
  EXPECT_GE(cpc, 3);  // the person in each frame
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST(Import, OniFilesOfTwoKinectsWithACalibration) {
  testing::TempDir dir("import_oni");
  const Calibration kinects = testing::SceneKinects(2);
  const std::vector<SyntheticScene> scenes = {testing::PeopleAndBoxes({{0.0, 0.0}}, {}),
                                              testing::PeopleAndBoxes({{0.4, 0.2}}, {})};
  ImportInputs inputs;
  for (int k = 0; k < 2; ++k) {
    const std::string path = dir.File("kinect" + std::to_string(k + 1) + "_take.oni");
    testing::WriteCaptureOni(path, scenes, kinects, k);
    inputs.kinect_files.push_back({path});
  }
  inputs.calibration_path = dir.File("platform.yml");
  WriteCalibration(inputs.calibration_path, kinects);
  inputs.session = "take1";
  const std::string out = dir.File("recording");
  const ImportSummary summary = ImportRecording(inputs, out);
  EXPECT_EQ(summary.kinects, 2);
  EXPECT_EQ(summary.frames, 2);
  EXPECT_TRUE(summary.oni);
  const RecordingInfo info = ReadRecordingInfo(out);
  EXPECT_EQ(info.kinect_count, 2);
  EXPECT_TRUE(info.has_oni);
  ASSERT_EQ(info.sessions.size(), 1u);
  EXPECT_EQ(info.sessions[0], "take1");
  EXPECT_EQ(testing::ReadBytes(SessionOniPath(out, "take1", 2)),
            testing::ReadBytes(inputs.kinect_files[1][0]));
  const Calibration copied = ReadCalibration(out + "/calibration_initial.yml");
  ASSERT_EQ(copied.kinects.size(), 2u);
  EXPECT_NEAR((copied.kinects[1].world_from_kinect.translation -
               kinects.kinects[1].world_from_kinect.translation)
                  .norm(),
              0.0, 1e-6);
  int frames = 0;
  ForEachRecordingFrame(
      out, copied, ReconstructOptions(), Shard(), "calibration",
      [&](const std::string& session, int frame, std::vector<OrganizedView>* views, double) {
        EXPECT_EQ(session, "take1");
        EXPECT_EQ(frame, frames++);
        EXPECT_EQ(views->size(), 2u);
      });
  EXPECT_EQ(frames, 2);
}

}  // namespace
}  // namespace cylhon
