#include "io/recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

TEST(Recording, InfoAndLabelsRoundTrip) {
  testing::TempDir dir("recording");
  RecordingInfo info;
  info.kinect_count = 3;
  info.has_pcd = true;
  info.sessions = {"s0000", "s0001"};
  info.provenance = "cylhon simulate (test)";
  WriteRecordingInfo(dir.path().string(), info);
  const RecordingInfo read = ReadRecordingInfo(dir.path().string());
  EXPECT_EQ(read.sessions, info.sessions);
  EXPECT_TRUE(read.has_pcd);
  EXPECT_EQ(read.provenance, info.provenance);

  std::vector<FrameLabel> labels(2);
  labels[0] = {"s0000", 0,   "human", "Reallusion/Bob", 37.5, "train", 0.1,
               -0.2,    0.3, 1.8,     "walking",        0.72, 0.31};
  labels[1] = {"s0001", 3,   "object", "default/lamp", NAN, "test_hard", 0, 0, 0.2, 1.6,
               "",      NAN, NAN};
  WriteLabels(dir.File("labels.csv"), labels);
  const auto back = ReadLabels(dir.File("labels.csv"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].subject, "Reallusion/Bob");
  EXPECT_DOUBLE_EQ(back[0].frontal_deg, 37.5);
  EXPECT_EQ(back[0].pose, "walking");
  EXPECT_DOUBLE_EQ(back[0].visible_fraction, 0.72);
  EXPECT_DOUBLE_EQ(back[0].nearest_object_m, 0.31);
  EXPECT_TRUE(std::isnan(back[1].frontal_deg));
  EXPECT_EQ(back[1].pose, "");
  EXPECT_TRUE(std::isnan(back[1].visible_fraction));
  EXPECT_EQ(back[1].SampleId(), "s0001/3");
  EXPECT_EQ(SessionPcdPath("r", "s0001", 2, 7), "r/sessions/s0001/kinect2_0007.pcd");
}

TEST(Recording, LabelsWithoutTheDifficultyColumnsStillRead) {
  // Recordings made before the pose, visible_fraction and nearest_object_m columns existed.
  testing::TempDir dir("recording_old_labels");
  std::ofstream(dir.File("labels.csv"))
      << "session,frame,class,subject,frontal_deg,split,x_m,y_m,radius_m,height_m\n"
      << "s0000,0,human,Reallusion/Bob,37.5,train,0.1,-0.2,0.3,1.8\n";
  const auto back = ReadLabels(dir.File("labels.csv"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].pose, "");
  EXPECT_TRUE(std::isnan(back[0].visible_fraction));
  EXPECT_TRUE(std::isnan(back[0].nearest_object_m));
}

TEST(Recording, BadFilesAreNamed) {
  testing::TempDir dir("recording_bad");
  EXPECT_THROW(ReadRecordingInfo(dir.path().string()), Error);
  std::ofstream(dir.File("recording.ini")) << "[recording]\nkinect_cuont = 3\nsessions = a\n";
  try {
    ReadRecordingInfo(dir.path().string());
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("kinect_cuont"), std::string::npos) << error.what();
  }
  std::ofstream(dir.File("labels.csv"))
      << "session,frame,class,subject,frontal_deg,split,x_m,y_m,radius_m,height_m\n"
         "s0,0,alien,x,0,train,0,0,0,0\n";
  try {
    ReadLabels(dir.File("labels.csv"));
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("labels.csv:2"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cylhon
