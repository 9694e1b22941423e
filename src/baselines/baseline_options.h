// The [baselines] section: settings of the Table 2 comparison (paper §3.3) that are not the
// descriptor's or the SVM's: PCL's people SVM, which data choose the baselines' thresholds, how
// detections are matched, the figure sheet.
#pragma once

#include <string>

#include "core/config.h"

namespace cylhon {

struct BaselineOptions {
  std::string scenes_dataset = "scenes";  // the complex scenes (candidates/<name>.h5): the test set
  std::string threshold_dataset =
      "train";                     // subject-disjoint training data that choose the HOG and
                                   // PCL-people thresholds (max F1), never the test scenes
  int threshold_max_frames = 300;  // at most this many frames of it (chosen by hash of the id)
  std::string pcl_svm_path;        // PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml
                                   // (empty: the vendored copy in data/pcl/)
  int min_visible_points = 30;     // HOG: the part a Kinect saw needs this many points
  double match_distance_m = 0.4;   // PCL people: detection ↔ candidate centroid (floor, m)
  double person_margin_m = 0.15;   // PCL people: detection ↔ person label, radius + margin
  int sheet_scenes = 4;            // scenes on the disagreement sheet (Fig. 12)
};
const OptionsBinding<BaselineOptions>& BaselineOptionsBinding();
/// \brief options.pcl_svm_path, or the vendored copy (DefaultPclSvmPath()) when it is empty.
std::string PclSvmPath(const BaselineOptions& options);

}  // namespace cylhon
