// Reconstruct() on recordings written to disk (ONI and PCD paths): a good recording gives its labelled
// candidate; a missing Kinect, a truncated/corrupt ONI or PCD and a calibration with the wrong Kinect
// count are errors naming the file.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <fstream>

#include "cpc/reconstruct.h"
#include "cpc/synthetic_scene.h"
#include "io/oni.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

struct TestRecording {
  std::string dir;
  Calibration calibration = RingOfKinects(3, 2.5, 2.2, Eigen::Vector3d(0, 0, 0.9));
  std::vector<DepthImage> depths;

  TestRecording(const std::string& name, bool oni) {
    dir = testing::TempDir() + "/cpc_recording_" + name;
    fs::remove_all(dir);
    fs::create_directories(dir + "/sessions/s1");
    SyntheticScene scene = SyntheticScene::Room(3.0);
    scene.cylinders.push_back({Eigen::Vector2d(0.4, 0.2), 0.2, 1.7});
    for (const auto& kinect : calibration.kinects) depths.push_back(RenderDepth(scene, kinect));

    RecordingInfo info;
    info.kinect_count = 3;
    info.has_oni = oni;
    info.has_pcd = !oni;
    info.sessions = {"s1"};
    info.has_calibration_target = false;
    info.provenance = "reconstruct_bad_input_test";
    WriteRecordingInfo(dir, info);
    WriteCalibration(dir + "/calibration_initial.yml", calibration);
    FrameLabel label{"s1", 0, "human", "p07", 45.0, "test", 0.4, 0.2, 0.2, 1.7, "standing"};
    WriteLabels(dir + "/labels.csv", {label});

    for (int k = 0; k < 3; ++k) {
      if (oni) {
        OniStreamInfo stream;
        stream.has_color = false;
        OniFrame frame;
        frame.depth_mm = depths[k].depth_mm;
        WriteOni(SessionOniPath(dir, "s1", k + 1), stream, {frame});
      } else {
        const OrganizedView view = BackProjectDepth(depths[k], calibration.kinects[k].intrinsics);
        pcl::PointCloud<pcl::PointXYZRGBA> cloud(view.width, view.height);
        for (size_t i = 0; i < view.points_in_camera.size(); ++i) {
          cloud[i].getVector3fMap() = view.points_in_camera[i];
        }
        cloud.is_dense = false;
        CYLHON_CHECK(pcl::io::savePCDFileBinary(SessionPcdPath(dir, "s1", k + 1, 0), cloud) == 0);
      }
    }
  }
  ~TestRecording() { fs::remove_all(dir); }
};

std::string ErrorOf(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

void ExpectOneLabelledPerson(const CandidateSet& set) {
  int cpc = 0;
  for (const Candidate& candidate : set.candidates) {
    EXPECT_EQ(candidate.sample_id, "s1/0");
    EXPECT_EQ(candidate.label, 1);
    EXPECT_EQ(candidate.subject, "p07");
    EXPECT_FLOAT_EQ(candidate.frontal_deg, 45.0f);
    cpc += candidate.view == -1;
  }
  EXPECT_EQ(cpc, 1);
  EXPECT_EQ(set.candidates.size(), 4u);  // the CPC and the three Kinects' parts
  EXPECT_EQ(set.attributes.count("reconstruct_options"), 1u);
  EXPECT_EQ(set.attributes.count("git_commit"), 1u);
}

TEST(ReconstructRecording, OniRecordingGivesTheLabelledCandidate) {
  TestRecording recording("oni_good", true);
  ExpectOneLabelledPerson(Reconstruct(recording.dir, recording.calibration, ReconstructOptions()));
  // Shard 2/2 owns no frame of a one-frame recording.
  EXPECT_TRUE(Reconstruct(recording.dir, recording.calibration, ReconstructOptions(), Shard{2, 2})
                  .candidates.empty());
}

TEST(ReconstructRecording, PcdRecordingGivesTheLabelledCandidate) {
  TestRecording recording("pcd_good", false);
  ExpectOneLabelledPerson(Reconstruct(recording.dir, recording.calibration, ReconstructOptions()));
}

TEST(ReconstructRecording, MissingKinectNamesTheFile) {
  TestRecording recording("missing", true);
  fs::remove(SessionOniPath(recording.dir, "s1", 2));
  const std::string error =
      ErrorOf([&] { Reconstruct(recording.dir, recording.calibration, ReconstructOptions()); });
  EXPECT_NE(error.find("kinect2.oni"), std::string::npos) << error;
}

TEST(ReconstructRecording, CalibrationWithAnotherKinectCountNamesTheFile) {
  TestRecording recording("count", true);
  Calibration two = recording.calibration;
  two.kinects.pop_back();
  const std::string error = ErrorOf(
      [&] { Reconstruct(recording.dir, two, ReconstructOptions(), Shard(), "my_calibration.yml"); });
  EXPECT_NE(error.find("my_calibration.yml"), std::string::npos) << error;
}

TEST(ReconstructRecording, TruncatedOniNamesTheFile) {
  TestRecording recording("truncated", true);
  const std::string path = SessionOniPath(recording.dir, "s1", 3);
  fs::resize_file(path, fs::file_size(path) / 2);
  const std::string error =
      ErrorOf([&] { Reconstruct(recording.dir, recording.calibration, ReconstructOptions()); });
  EXPECT_NE(error.find("kinect3.oni"), std::string::npos) << error;
}

TEST(ReconstructRecording, CorruptPcdNamesTheFile) {
  TestRecording recording("corrupt_pcd", false);
  const std::string path = SessionPcdPath(recording.dir, "s1", 2, 0);
  std::ofstream(path, std::ios::trunc) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\ngarbage\n";
  const std::string error =
      ErrorOf([&] { Reconstruct(recording.dir, recording.calibration, ReconstructOptions()); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

}  // namespace
}  // namespace cylhon
