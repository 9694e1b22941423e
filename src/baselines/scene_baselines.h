// The image/cloud baselines of Table 2 (paper §3.3) over a recording's candidates: for every CPC
// candidate of the chosen frames, OpenCV HOG's score of its crop in each Kinect's RGB image
// (hog_crop.h) and the best confidence of PCL's people detections (pcl_people.h) near it on the
// floor; plus every detection in world coordinates, for person-level matching.
#pragma once

#include <Eigen/Core>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "baselines/baseline_options.h"
#include "baselines/hog_crop.h"
#include "baselines/pcl_people.h"
#include "io/calibration_file.h"
#include "io/stores.h"

namespace cylhon {

/// \brief The score of a Kinect that does not see a candidate / of a candidate no PCL detection is
/// near.
constexpr double kNoBaselineScore = -1e6;

/// \brief One CPC candidate with the parts each Kinect saw (pointers into the CandidateSet).
struct SceneCandidate {
  int64_t index = -1;  // in the candidate store
  const Candidate* cpc = nullptr;
  std::vector<const Candidate*> parts;  // [kinect], null when that Kinect saw too little
  Eigen::Vector2d floor_xy = Eigen::Vector2d::Zero();  // centroid on the floor (world, m)
};

/// \brief One PCL people detection, its feet on the floor in the world frame.
struct WorldDetection {
  int kinect = 0;  // 0-based
  Eigen::Vector2d floor_xy = Eigen::Vector2d::Zero();
  double confidence = 0;
};

/// \brief HOG and PCL-people scores of a dataset's CPC candidates (rows in frame order).
struct BaselineScores {
  int kinects = 0;
  std::vector<SceneCandidate> rows;
  std::vector<std::vector<double>> hog;  // [row][kinect], kNoBaselineScore when not visible
  std::vector<std::vector<double>> pcl;  // [row][kinect], kNoBaselineScore when no detection near
  std::map<std::string, std::vector<WorldDetection>> detections;  // per sample id
  std::map<std::string, CropBox> boxes;                           // "row/kinect" -> the HOG crop
  std::string recording;
  Calibration calibration;
};

/// \brief The store's CPC candidates (each followed by its per-Kinect parts) grouped by sample id.
std::map<std::string, std::vector<SceneCandidate>> GroupBySample(const CandidateSet& set,
                                                                 int kinects);

/// \brief Runs HOG on every candidate crop and PCL's people detector on every Kinect frame of (at
/// most max_frames, chosen by a hash of the sample id and `seed`) samples of `set`, reading the RGB
/// and depth frames from `recording` (ONI) and its calibration (the store's calibration_file, else
/// calibration.yml, else calibration_initial.yml). `keep_images`: samples whose RGB frames are
/// copied into `images` (one per Kinect). Throws cylhon::Error naming the file for a missing ONI,
/// no colour stream or a calibration of the wrong Kinect count.
BaselineScores ScoreBaselines(const CandidateSet& set, const std::string& recording,
                              const std::string& name, const BaselineOptions& options,
                              const PclPeopleDetector& detector, uint64_t seed, int max_frames,
                              const std::set<std::string>& keep_images,
                              std::map<std::string, std::vector<RgbImage>>* images);

/// \brief The threshold with the best F1 (predict human when score >= threshold; tied scores move
/// together), among scores above kNoBaselineScore; 0 when there is none. `best_f1`: its F1.
double BestF1Threshold(const std::vector<double>& scores, const std::vector<bool>& is_human,
                       double* best_f1 = nullptr);

}  // namespace cylhon
