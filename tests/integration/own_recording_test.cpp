// A user's own captures through the real CLI: one Kinect's PCD frames with no labels.csv
// -> cylhon import --estimate-floor -> reconstruct -> describe -> detect. The model is a real
// libsvm model trained here by `cylhon train` on a tiny labelled recording of analytic scenes
// (crude people: vertical cylinders; objects: boxes; tests/support/synthetic_capture.h), so the
// test does not depend on the shipped models (detect without --model: default_model_test.cpp).
// Seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "io/calibration_file.h"
#include "io/stores.h"
#include "support/cylhon_command.h"
#include "support/synthetic_capture.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

using testing::Cylhon;

struct CsvDetection {
  std::string session;
  int frame = 0;
  double x_m = 0, y_m = 0, score = 0, facing_deg = 0;
  std::string method;
};

std::vector<CsvDetection> ReadDetections(const std::string& path) {
  std::istringstream lines(testing::ReadBytes(path));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "session,frame,x_m,y_m,score,facing_deg,method") << path;
  std::vector<CsvDetection> rows;
  while (std::getline(lines, line)) {
    CsvDetection row;
    char session[64], method[64];
    EXPECT_EQ(std::sscanf(line.c_str(), "%63[^,],%d,%lf,%lf,%lf,%lf,%63s", session, &row.frame,
                          &row.x_m, &row.y_m, &row.score, &row.facing_deg, method),
              7)
        << line;
    row.session = session;
    row.method = method;
    rows.push_back(row);
  }
  return rows;
}

// The scenes: frame f of the user's capture has people_xy[f] and boxes_xy[f] (scene world).
const std::vector<testing::LabelledScene> kOwnScenes = {
    {{{0.2, -0.7}, {0.0, 0.6}}, {{-0.9, 0.0}}},
    {{{-0.3, -0.5}, {0.4, 0.3}}, {}},
};

class OwnRecording : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("own_recording");
    const Calibration kinect = testing::SceneKinects(1);
    // Training: a labelled recording, one person and one box per frame at varied places.
    const std::vector<testing::LabelledScene> training = testing::OnePersonOneBoxTrainingScenes();
    const std::string labelled = dir_->File("labelled");
    testing::WriteLabelledRecording(labelled, training, kinect);
    Cylhon("reconstruct --quiet --recording " + labelled + " --out " +
           dir_->File("train_candidates.h5"));
    Cylhon("describe --quiet --candidates " + dir_->File("train_candidates.h5") + " --out " +
           dir_->File("train_descriptors.h5"));
    model_ = dir_->File("model.svm");
    // C = 512 (the top of the default grid): the L1-normalised descriptor's entries are small, so
    // at gamma = 1/D the RBF needs a large C to separate 10 human rows from 40 object rows; at C =
    // 1 every cylinder scores about the class prior (0.2).
    Cylhon("train --quiet --set svm.grid_search=false --set svm.c=512 --descriptors " +
           dir_->File("train_descriptors.h5") + " --out " + model_);

    // The user's own capture: PCD frames of one Kinect, no labels, no calibration.
    std::string files;
    for (size_t f = 0; f < kOwnScenes.size(); ++f) {
      const std::string path = dir_->File("own_" + std::to_string(f) + ".pcd");
      testing::WriteCapturePcd(
          path, testing::PeopleAndBoxes(kOwnScenes[f].people_xy, kOwnScenes[f].boxes_xy), kinect,
          0);
      files += " " + path;
    }
    recording_ = dir_->File("own");
    Cylhon("import --quiet --out " + recording_ + " --estimate-floor --kinect1" + files);
    // Scene world -> the imported world (whose floor and heading the import estimated).
    const Calibration imported = ReadCalibration(recording_ + "/calibration_initial.yml");
    imported_from_scene_ = new Rigid3(imported.kinects[0].world_from_kinect *
                                      kinect.kinects[0].world_from_kinect.Inverse());
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete imported_from_scene_;
  }
  static Eigen::Vector2d InImported(const Eigen::Vector2d& scene_xy) {
    return ((*imported_from_scene_) * Eigen::Vector3d(scene_xy.x(), scene_xy.y(), 0)).head<2>();
  }

  static testing::TempDir* dir_;
  static std::string model_;
  static std::string recording_;
  static Rigid3* imported_from_scene_;
};
testing::TempDir* OwnRecording::dir_ = nullptr;
std::string OwnRecording::model_;
std::string OwnRecording::recording_;
Rigid3* OwnRecording::imported_from_scene_ = nullptr;

TEST_F(OwnRecording, ImportReconstructDescribeRunWithoutLabels) {
  ASSERT_TRUE(fs::exists(recording_ + "/recording.ini"));
  EXPECT_FALSE(fs::exists(recording_ + "/labels.csv"));
  EXPECT_NE(Cylhon("info " + recording_).find("labels.csv: none"), std::string::npos);
  const std::string candidates = dir_->File("own_candidates.h5");
  Cylhon("reconstruct --quiet --recording " + recording_ + " --out " + candidates);
  const CandidateSet set = ReadCandidates(candidates);
  std::map<std::string, int> per_frame;
  for (const Candidate& candidate : set.candidates) {
    if (candidate.view != -1) continue;
    EXPECT_EQ(candidate.label, -1);  // no labels: every candidate a background remnant
    ++per_frame[candidate.sample_id];
  }
  EXPECT_GE(per_frame["capture/0"], 2);  // two people (and a box)
  EXPECT_GE(per_frame["capture/1"], 2);
  const std::string descriptors = dir_->File("own_descriptors.h5");
  Cylhon("describe --quiet --candidates " + candidates + " --out " + descriptors);
  EXPECT_GT(ReadDescriptors(descriptors).rows(), 0u);
}

// Every person of every frame has a detection within 0.3 m on the floor; prints what was found.
void ExpectEveryPersonFound(
    const std::vector<CsvDetection>& rows, const std::string& method,
    const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& to_imported,
    int* false_positives) {
  *false_positives = 0;
  for (const CsvDetection& row : rows) {
    EXPECT_EQ(row.session, "capture");
    EXPECT_EQ(row.method, method);
    EXPECT_GE(row.score, 0.5);
    double nearest = 1e9;
    for (const auto& person : kOwnScenes.at(row.frame).people_xy) {
      nearest = std::min(nearest, (to_imported(person) - Eigen::Vector2d(row.x_m, row.y_m)).norm());
    }
    std::printf(
        "  %s frame %d: (%.2f, %.2f) score %.3f facing %.0f, %.2f m from the nearest person\n",
        method.c_str(), row.frame, row.x_m, row.y_m, row.score, row.facing_deg, nearest);
    *false_positives += nearest > 0.3;
  }
  for (size_t f = 0; f < kOwnScenes.size(); ++f) {
    for (const auto& person : kOwnScenes[f].people_xy) {
      const Eigen::Vector2d truth = to_imported(person);
      bool found = false;
      for (const CsvDetection& row : rows) {
        found |= row.frame == static_cast<int>(f) &&
                 (truth - Eigen::Vector2d(row.x_m, row.y_m)).norm() <= 0.3;
      }
      EXPECT_TRUE(found) << method << ": frame " << f << " person at " << truth.transpose();
    }
  }
}

TEST_F(OwnRecording, DetectFindsThePeopleWithTheScanAndTheClusters) {
  const std::string scan = dir_->File("detections_scan.csv");
  Cylhon("detect --quiet --recording " + recording_ + " --model " + model_ + " --out " + scan);
  int false_positives = 0;
  ExpectEveryPersonFound(ReadDetections(scan), "scan", InImported, &false_positives);
  EXPECT_EQ(false_positives, 0);
  // The same config gives the same bytes.
  const std::string again = dir_->File("detections_again.csv");
  Cylhon("detect --quiet --recording " + recording_ + " --model " + model_ + " --out " + again);
  EXPECT_EQ(testing::ReadBytes(again), testing::ReadBytes(scan));

  const std::string clusters = dir_->File("detections_clusters.csv");
  Cylhon("detect --quiet --method clusters --recording " + recording_ + " --model " + model_ +
         " --out " + clusters);
  ExpectEveryPersonFound(ReadDetections(clusters), "clusters", InImported, &false_positives);
  EXPECT_EQ(false_positives, 0);
}

// --preview: one whole PNG per drawn frame (Kinect tile 640 × 480 beside the 480 px top view), the
// cap honoured and said, no temporary file left; the PCDs have no colour, so the depth is drawn.
TEST_F(OwnRecording, PreviewDrawsTheFirstFramesAsPngs) {
  const std::string preview = dir_->File("preview/sub");
  const std::string log = Cylhon(
      "detect --method clusters --recording " + recording_ + " --model " + model_ + " --out " +
      dir_->File("detections_preview.csv") + " --preview " + preview + " --preview-frames 1");
  EXPECT_NE(log.find("preview: 1 of 2 frames drawn"), std::string::npos) << log;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(preview)) {
    names.push_back(entry.path().filename().string());
  }
  ASSERT_EQ(names, std::vector<std::string>{"capture_f0000.png"});
  const cv::Mat image = cv::imread(preview + "/capture_f0000.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640 + 480);
  EXPECT_EQ(image.rows, 480);
  // Where the first detection's cylinder axis meets the floor, Kinect 1 shows the drawing (colour),
  // not the grey of the depth.
  const auto rows = ReadDetections(dir_->File("detections_preview.csv"));
  ASSERT_FALSE(rows.empty());
  const Calibration imported = ReadCalibration(recording_ + "/calibration_initial.yml");
  const KinectCalibration& kinect = imported.kinects[0];
  const Eigen::Vector2d foot = kinect.intrinsics.Project(
      kinect.world_from_kinect.Inverse() * Eigen::Vector3d(rows[0].x_m, rows[0].y_m, 0.0));
  ASSERT_TRUE(foot.x() >= 2 && foot.y() >= 2 && foot.x() < 638 && foot.y() < 478) << foot;
  bool coloured = false;
  for (int dv = -2; dv <= 2; ++dv) {
    for (int du = -2; du <= 2; ++du) {
      const cv::Vec3b pixel = image.at<cv::Vec3b>(cvRound(foot.y()) + dv, cvRound(foot.x()) + du);
      coloured |= pixel[0] != pixel[1] || pixel[1] != pixel[2];
    }
  }
  EXPECT_TRUE(coloured) << "no drawing at " << foot.transpose();
  EXPECT_NE(Cylhon("detect --help").find("--preview-frames"), std::string::npos);
}

TEST_F(OwnRecording, NobodyThereGivesOnlyTheHeader) {
  const std::string path = dir_->File("empty_0.pcd");
  testing::WriteCapturePcd(path, testing::PeopleAndBoxes({}, {{0.0, 0.0}}),
                           testing::SceneKinects(1), 0);
  const std::string empty = dir_->File("empty");
  Cylhon("import --quiet --out " + empty + " --estimate-floor --kinect1 " + path);
  const std::string out = dir_->File("detections_empty.csv");
  Cylhon("detect --quiet --recording " + empty + " --model " + model_ + " --out " + out);
  EXPECT_EQ(testing::ReadBytes(out), "session,frame,x_m,y_m,score,facing_deg,method\n");
}

TEST_F(OwnRecording, BadInputsAreRefusedNamingTheFile) {
  // Frame counts that differ between Kinects: exit 1, one line naming the file, nothing written.
  const std::string extra = dir_->File("own_1.pcd");
  const std::string out = dir_->File("mismatched");
  const std::string message =
      Cylhon("import --out " + out + " --calibration " + recording_ +
                 "/calibration_initial.yml --kinect1 " + dir_->File("own_0.pcd") + " " + extra +
                 " --kinect2 " + extra,
             1);
  EXPECT_NE(message.find("error: " + extra + ": --kinect2 has 1 frames but --kinect1 has 2"),
            std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(out));
  // A model of another descriptor layout is refused naming the option.
  const std::string refused =
      Cylhon("detect --set descriptor.radial_cuts=4 --recording " + recording_ + " --model " +
                 model_ + " --out " + dir_->File("y.csv"),
             1);
  EXPECT_NE(refused.find("radial_cuts"), std::string::npos) << refused;
  EXPECT_FALSE(fs::exists(dir_->File("y.csv")));
  EXPECT_NE(Cylhon("import --help").find("--estimate-floor"), std::string::npos);
  EXPECT_NE(Cylhon("detect --help").find("session,frame,x_m,y_m,score,facing_deg,method"),
            std::string::npos);
}

}  // namespace
}  // namespace cylhon
