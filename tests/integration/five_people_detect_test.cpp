// The detector's goal on a real frame: PCL's five_people.pcd (one Kinect v1, five people seen
// from behind, two nearly touching; data/pcl/PROVENANCE.md) through `cylhon import
// --estimate-floor` and `cylhon detect` with the shipped single-view model at the default settings
// finds the five people within 0.3 m on the floor and nothing else within 3.5 m of the camera.
// The second half holds since the shipped models train with the scan's own negatives
// ([scan_negatives] in configs/models.ini): before, a cylinder 0.43 m off a person's centre scored
// 0.63 and survived the non-maximum suppression as a sixth detection 2.9 m from the camera.
// Skipped while no model ships (before `make reproduce` has written models/spc.svm.xz, or
// $CYLHON_MODELS_DIR's).
//
// The people's positions: the floor centroids of the five person candidates that
// tests/cpc/five_people_test.cpp's reconstruction (cluster_tolerance_m = 0.025, each person its own
// candidate, feet at the floor, tops 1.72-1.80 m) prints, in the floor frame EstimateFloorAlignment
// gives, which is the import's (the camera above the origin, the same floor estimate: the
// clusters of `cylhon reconstruct` on the imported recording land within 0.01 m of them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "detect/default_models.h"
#include "io/calibration_file.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

const Eigen::Vector2d kPeople[] = {
    {-0.92, 2.06}, {-0.59, 2.36}, {0.73, 1.85}, {0.43, 2.56}, {0.06, 2.75}};

struct FivePeopleRun {
  std::vector<Eigen::Vector2d> detections;
  std::vector<bool> person_matched, detection_matched;
  Eigen::Vector2d camera_xy;
};

// import --estimate-floor, detect with the default model, and the greedy one-to-one matching.
void RunFivePeople(FivePeopleRun* run) {
  testing::TempDir dir("five_people_detect");
  const std::string recording = dir.File("five_people");
  std::string output;
  ASSERT_EQ(testing::RunCommand(std::string(CYLHON_BINARY) + " import --quiet --out " + recording +
                                    " --estimate-floor --kinect1 " + CYLHON_DATA_DIR +
                                    "/pcl/five_people.pcd",
                                &output),
            0)
      << output;
  const std::string csv = dir.File("detections.csv");
  ASSERT_EQ(testing::RunCommand(
                std::string(CYLHON_BINARY) + " detect --recording " + recording + " --out " + csv,
                &output),
            0)
      << output;
  std::printf("%s", output.c_str());
  run->camera_xy = ReadCalibration(recording + "/calibration_initial.yml")
                                        .kinects[0]
                                        .world_from_kinect.translation.head<2>();

  // Greedy one-to-one matching, nearest pairs first (five people, a handful of detections).
  std::vector<Eigen::Vector2d>& detections = run->detections;
  std::istringstream lines(testing::ReadBytes(csv));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    double x = 0, y = 0, score = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%*[^,],%*d,%lf,%lf,%lf", &x, &y, &score), 3) << line;
    std::printf("  detection (%.2f, %.2f) score %.3f, %.2f m from the camera\n", x, y, score,
                (Eigen::Vector2d(x, y) - run->camera_xy).norm());
    detections.emplace_back(x, y);
  }
  std::vector<bool>& person_matched = run->person_matched;
  std::vector<bool>& detection_matched = run->detection_matched;
  person_matched.assign(5, false);
  detection_matched.assign(detections.size(), false);
  for (int round = 0; round < 5; ++round) {
    double best = 0.3;
    int best_person = -1, best_detection = -1;
    for (int p = 0; p < 5; ++p) {
      for (size_t d = 0; d < detections.size(); ++d) {
        if (person_matched[p] || detection_matched[d]) continue;
        const double distance = (kPeople[p] - detections[d]).norm();
        if (distance <= best) {
          best = distance;
          best_person = p;
          best_detection = static_cast<int>(d);
        }
      }
    }
    if (best_person < 0) break;
    person_matched[best_person] = detection_matched[best_detection] = true;
  }
}

TEST(FivePeopleDetect, ImportThenDetectFindsEachOfTheFivePeople) {
  const std::string model = DefaultModelsDir() + "/spc.svm.xz";
  if (!fs::exists(model)) GTEST_SKIP() << model << " does not exist yet (make reproduce)";
  FivePeopleRun run;
  ASSERT_NO_FATAL_FAILURE(RunFivePeople(&run));
  for (int p = 0; p < 5; ++p) {
    EXPECT_TRUE(run.person_matched[p])
        << "no detection within 0.3 m of the person at " << kPeople[p].transpose();
  }
}

TEST(FivePeopleDetect, NothingElseWithin3_5mOfTheCamera) {
  const std::string model = DefaultModelsDir() + "/spc.svm.xz";
  if (!fs::exists(model)) GTEST_SKIP() << model << " does not exist yet (make reproduce)";
  FivePeopleRun run;
  ASSERT_NO_FATAL_FAILURE(RunFivePeople(&run));
  for (size_t d = 0; d < run.detections.size(); ++d) {
    if (!run.detection_matched[d]) {
      EXPECT_GT((run.detections[d] - run.camera_xy).norm(), 3.5)
          << "a detection at " << run.detections[d].transpose() << " is no one of the five";
    }
  }
}

}  // namespace
}  // namespace cylhon
