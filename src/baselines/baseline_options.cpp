#include "baselines/baseline_options.h"

#include "baselines/pcl_people.h"

namespace cylhon {
std::string PclSvmPath(const BaselineOptions& options) {
  if (!options.pcl_svm_path.empty()) return options.pcl_svm_path;
  return DefaultPclSvmPath();
}

const OptionsBinding<BaselineOptions>& BaselineOptionsBinding() {
  static const auto* binding = [] {
    using O = BaselineOptions;
    auto* b =
        new OptionsBinding<O>("baselines", "Table 2 baselines: HOG, PCL people detector, ESF, VFH");
    b->Text("scenes_dataset", &O::scenes_dataset, "complex-scenes dataset (the test set of table2)")
        .Text("threshold_dataset", &O::threshold_dataset,
              "training dataset whose candidates choose the HOG / PCL-people thresholds (max F1)")
        .Int("threshold_max_frames", &O::threshold_max_frames, 1, 1000000,
             "frames of it used at most")
        .Text("pcl_svm_path", &O::pcl_svm_path,
              "PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml (empty: the copy in data/pcl/)")
        .Int("min_visible_points", &O::min_visible_points, 1, 1000000,
             "HOG: points a Kinect must have seen of a candidate to score it")
        .Real("match_distance_m", &O::match_distance_m, 0.01, 5.0,
              "PCL people: floor distance from a detection to a candidate's centroid (m)")
        .Real("person_margin_m", &O::person_margin_m, 0.0, 5.0,
              "PCL people: margin added to the person's footprint radius when matching (m)")
        .Int("sheet_scenes", &O::sheet_scenes, 0, 50, "scenes on the disagreement sheet (Fig. 12)");
    return b;
  }();
  return *binding;
}

}  // namespace cylhon
