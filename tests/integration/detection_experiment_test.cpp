// `cylhon experiment detection` end to end on tiny analytic recordings
// (tests/support/synthetic_capture.h: two Kinects, crude cylinder people and boxes, labels.csv):
// a tiny complete-cloud model trained here by cylhon train (as default_model_test does), then the
// experiment over one recording with every method; the files exist, metrics.csv has one row per
// method and setting with consistent numbers, the same config gives the same bytes, and a missing
// recording is one line naming it. About 45 s.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/cylhon_command.h"
#include "support/synthetic_capture.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

using testing::Cylhon;

std::vector<std::map<std::string, std::string>> CsvRecords(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> records;
  for (std::string line; std::getline(file, line);) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (header.empty()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> record;
    for (size_t i = 0; i < header.size() && i < fields.size(); ++i) record[header[i]] = fields[i];
    records.push_back(record);
  }
  return records;
}

class DetectionExperiment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("detection_experiment");
    const std::vector<testing::LabelledScene> training = testing::OnePersonOneBoxTrainingScenes();
    const std::string labelled = dir_->File("labelled");
    testing::WriteLabelledRecording(labelled, training, testing::SceneKinects(2));
    const std::string candidates = dir_->File("train_candidates.h5");
    Cylhon("reconstruct --quiet --recording " + labelled + " --out " + candidates);
    models_ = dir_->File("models");
    fs::create_directories(models_);
    const std::string descriptors = dir_->File("cpc_descriptors.h5");
    Cylhon("describe --quiet --set descriptor.views=cpc --candidates " + candidates + " --out " +
           descriptors);
    Cylhon("train --quiet --set svm.grid_search=false --set svm.c=512 --descriptors " +
           descriptors + " --out " + models_ + "/cpc.svm");
    // The recording the experiment scores: 2, 3 and 1 people, some boxes.
    work_ = dir_->File("work");
    testing::WriteLabelledRecording(work_ + "/recordings/tiny_people",
                                    {{{{0.2, -0.7}, {0.0, 0.6}}, {{-0.9, 0.0}}},
                                     {{{-0.3, -0.5}, {0.4, 0.3}, {-0.6, 0.6}}, {}},
                                     {{{0.1, 0.1}}, {{0.9, -0.5}}}},
                                    testing::SceneKinects(2));
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string Run(const std::string& out, const std::string& extra = "") {
    return Cylhon("experiment detection --quiet --set experiment.work_dir=" + work_ +
                  " --set experiment.detection_datasets=tiny_people" +
                  " --set experiment.detection_models_dir=" + models_ +
                  " --set eval.bootstrap_replicates=50 --out " + out + extra);
  }

  static testing::TempDir* dir_;
  static std::string models_, work_;
};
testing::TempDir* DetectionExperiment::dir_ = nullptr;
std::string DetectionExperiment::models_, DetectionExperiment::work_;

TEST_F(DetectionExperiment, WritesConsistentResultsForEveryMethod) {
  const std::string out = dir_->File("results/detection");
  Run(out);
  for (const char* file : {"metrics.csv", "pr.csv", "pr.png", "table.md", "run.ini", "commit.txt",
                           "detection.ini", "timing.txt"}) {
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  }
  const auto records = CsvRecords(out + "/metrics.csv");
  // scan, clusters, pcl-people-sc kinect1 / kinect2 / mean, pcl-people-cc.
  ASSERT_EQ(records.size(), 6u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"scan", "svm"},
      {"clusters", "svm"},
      {"pcl-people-sc", "kinect1"},
      {"pcl-people-sc", "kinect2"},
      {"pcl-people-sc", "mean of kinects"},
      {"pcl-people-cc", "nms merged"}};
  for (size_t i = 0; i < records.size(); ++i) {
    const auto& record = records[i];
    EXPECT_EQ(record.at("dataset"), "tiny_people");
    EXPECT_EQ(record.at("method"), expected[i].first) << i;
    EXPECT_EQ(record.at("setting"), expected[i].second) << i;
    EXPECT_EQ(record.at("people"), "6") << i;
    EXPECT_EQ(record.at("frames"), "3") << i;
    const long people = std::stol(record.at("people"));
    const long detections = std::stol(record.at("detections"));
    const long matched = std::stol(record.at("matched"));
    EXPECT_LE(matched, std::min(people, detections)) << i;
    EXPECT_GE(matched, 0) << i;
    for (const char* column : {"recall", "ap"}) {
      const double value = std::stod(record.at(column));
      EXPECT_GE(value, 0.0) << column << " " << i;
      EXPECT_LE(value, 1.0) << column << " " << i;
    }
    if (record.at("setting") != "mean of kinects") {
      EXPECT_NEAR(std::stod(record.at("recall")), double(matched) / people, 1e-4) << i;
      EXPECT_NEAR(std::stod(record.at("moda")),
                  1.0 - double(people + detections - 2 * matched) / double(people), 1e-4)
          << i;
      EXPECT_LE(std::stod(record.at("ap_low")), std::stod(record.at("ap")) + 1e-9) << i;
      EXPECT_GE(std::stod(record.at("ap_high")), std::stod(record.at("ap")) - 1e-9) << i;
    }
    if (record.at("method").rfind("pcl-people", 0) == 0) {
      EXPECT_EQ(record.at("facing_pairs"), "0") << "PCL estimates no facing";
      EXPECT_EQ(record.at("facing_mean_deg"), "nan");
    }
  }
  // The cylinder people stand apart: the scan finds most of them.
  EXPECT_GE(std::stod(records[0].at("recall")), 0.5) << testing::ReadBytes(out + "/metrics.csv");
  const std::string table = testing::ReadBytes(out + "/table.md");
  EXPECT_NE(table.find("On tiny_people, the highest AP:"), std::string::npos) << table;
  EXPECT_NE(table.find("scan reaches recall"), std::string::npos) << table;
  std::printf("%s\n%s", testing::ReadBytes(out + "/metrics.csv").c_str(), table.c_str());
  // The same config gives the same bytes, on any number of threads.
  const std::string again = dir_->File("results/again");
  Run(again, " --threads 2");
  for (const char* file : {"metrics.csv", "pr.csv", "table.md", "detection.ini", "pr.png"}) {
    EXPECT_EQ(testing::ReadBytes(out + "/" + file), testing::ReadBytes(again + "/" + file)) << file;
  }
}

// cylhon detect --method pcl-people reads no model: no shipped one is needed.
TEST_F(DetectionExperiment, DetectWithPclPeopleNeedsNoModel) {
  const std::string out = dir_->File("pcl.csv");
  const std::string log = Cylhon("detect --quiet --method pcl-people --recording " + work_ +
                                     "/recordings/tiny_people --out " + out,
                                 0, "CYLHON_MODELS_DIR=" + dir_->File("no_models"));
  const std::string csv = testing::ReadBytes(out);
  EXPECT_EQ(csv.rfind("session,frame,x_m,y_m,score,facing_deg,method\n", 0), 0u) << csv;
  std::printf("%s%s", log.c_str(), csv.c_str());
}

// Checked before any work (no model is needed to see it).
TEST(DetectionExperimentBadInput, AMissingRecordingIsOneLineNamingIt) {
  testing::TempDir dir("detection_missing");
  const std::string work = dir.File("work");
  testing::WriteLabelledRecording(work + "/recordings/tiny_people", {{{{0.0, 0.0}}, {}}},
                                  testing::SceneKinects(1));
  const std::string out = dir.File("results/missing");
  const std::string message =
      Cylhon("experiment detection --quiet --set experiment.work_dir=" + work +
                 " --set experiment.detection_datasets=tiny_people,crowd --out " + out,
             1);
  EXPECT_EQ(message.rfind("error: " + work + "/recordings/crowd: recording 'crowd' is missing", 0),
            0u)
      << message;
  EXPECT_EQ(message.find('\n'), message.size() - 1) << message;
  EXPECT_FALSE(fs::exists(out + "/metrics.csv"));
}

}  // namespace
}  // namespace cylhon
