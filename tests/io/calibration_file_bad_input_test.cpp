// Calibration YAML bad input: a missing file or node, a matrix of the wrong shape, a pose
// whose rotation is not orthonormal and a Kinect count that does not match the recording are each
// refused with the file and the node.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.h"
#include "io/calibration_file.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

const char kIntrinsics[] =
    "  K: !!opencv-matrix\n    rows: 3\n    cols: 3\n    dt: d\n"
    "    data: [580, 0, 320, 0, 580, 240, 0, 0, 1]\n  width: 640\n  height: 480\n";

// One kinect<i> node with the given 4x4 pose data ("" leaves the pose out).
std::string KinectNode(int index, const std::string& pose_data) {
  std::string node = "kinect" + std::to_string(index) + ":\n" + kIntrinsics;
  if (!pose_data.empty()) {
    node +=
        "  world_from_kinect: !!opencv-matrix\n    rows: 4\n    cols: 4\n    dt: d\n    data: [" +
        pose_data + "]\n";
  }
  return node;
}

const char kIdentity[] = "1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1";

std::string WriteYaml(testing::TempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = dir.File(name);
  std::ofstream(path) << "%YAML:1.0\n---\n" << body;
  return path;
}

std::string ReadError(const std::string& path) {
  try {
    ReadCalibration(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(CalibrationFileBadInput,
     WellFormedFileIsAccepted) {  // the helpers themselves make valid files
  testing::TempDir dir("calib_bad_good");
  const std::string path =
      WriteYaml(dir, "good.yml", KinectNode(1, kIdentity) + KinectNode(2, kIdentity));
  EXPECT_EQ(ReadError(path), "");
  EXPECT_EQ(ReadCalibration(path).kinects.size(), 2u);
}

TEST(CalibrationFileBadInput, MissingFileIsNamed) {
  testing::TempDir dir("calib_bad_missing");
  EXPECT_NE(ReadError(dir.File("missing.yml")).find("missing.yml"), std::string::npos);
}

TEST(CalibrationFileBadInput, NoKinectNodeIsNamed) {
  testing::TempDir dir("calib_bad_none");
  const std::string message = ReadError(WriteYaml(dir, "none.yml", "other: 1\n"));
  EXPECT_NE(message.find("none.yml"), std::string::npos) << message;
  EXPECT_NE(message.find("kinect1"), std::string::npos) << message;
}

TEST(CalibrationFileBadInput, MissingPoseNamesTheNode) {
  testing::TempDir dir("calib_bad_nopose");
  const std::string message = ReadError(WriteYaml(dir, "nopose.yml", KinectNode(1, "")));
  EXPECT_NE(message.find("nopose.yml: kinect1.world_from_kinect is missing"), std::string::npos)
      << message;
}

TEST(CalibrationFileBadInput, WrongMatrixShapeNamesTheNode) {
  testing::TempDir dir("calib_bad_shape");
  const std::string body =
      "kinect1:\n  K: !!opencv-matrix\n    rows: 2\n    cols: 2\n    dt: d\n    data: [580, 0, 0, "
      "580]\n"
      "  width: 640\n  height: 480\n";
  const std::string message = ReadError(WriteYaml(dir, "shape.yml", body));
  EXPECT_NE(message.find("kinect1.K must be 3x3, got 2x2"), std::string::npos) << message;
}

TEST(CalibrationFileBadInput, NonOrthonormalRotationIsRefused) {
  testing::TempDir dir("calib_bad_skewed");
  // kinect2's rotation has a sheared first row; kinect1 is fine, so the message must name kinect2.
  const std::string skewed = "1, 0.2, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1";
  const std::string message =
      ReadError(WriteYaml(dir, "skewed.yml", KinectNode(1, kIdentity) + KinectNode(2, skewed)));
  EXPECT_NE(message.find("skewed.yml: kinect2.world_from_kinect"), std::string::npos) << message;
  EXPECT_NE(message.find("not a rotation"), std::string::npos) << message;
  // A reflection (det -1) is orthonormal but not a rotation either.
  const std::string mirrored = "-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1";
  EXPECT_NE(
      ReadError(WriteYaml(dir, "mirrored.yml", KinectNode(1, mirrored))).find("not a rotation"),
      std::string::npos);
}

TEST(CalibrationFileBadInput, KinectCountMismatchNamesTheFile) {
  testing::TempDir dir("calib_bad_count");
  const std::string path =
      WriteYaml(dir, "two.yml", KinectNode(1, kIdentity) + KinectNode(2, kIdentity));
  const Calibration calibration = ReadCalibration(path);
  try {
    CheckKinectCount(calibration, 3, path);
    FAIL() << "a 2-Kinect calibration was accepted for a 3-Kinect recording";
  } catch (const Error& error) {
    EXPECT_NE(
        std::string(error.what()).find("two.yml: calibration has 2 Kinects, the recording has 3"),
        std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cylhon
