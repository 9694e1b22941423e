#include "experiments/experiment.h"

#include "core/error.h"
#include "core/log.h"

namespace cylhon {

const OptionsBinding<ExperimentOptions>& ExperimentOptionsBinding() {
  static const auto* binding = [] {
    using O = ExperimentOptions;
    auto* b =
        new OptionsBinding<O>("experiment", "The paper's experiments (cylhon experiment NAME)");
    b->Text("work_dir", &O::work_dir,
            "folder with candidates/<dataset>.h5 and the descriptor/model caches")
        .Text("train_dataset", &O::train_dataset,
              "training dataset (validation subjects are split from it)")
        .Text("test_datasets", &O::test_datasets, "comma list of test datasets")
        .Real("validation_fraction", &O::validation_fraction, 0.05, 0.9,
              "share of training subjects held out to choose parameters (never the test sets)")
        .Text("radius_values", &O::radius_values, "cylinder radius sweep, m (fig9, table1)")
        .Text("polyhedra", &O::polyhedra, "polyhedron sweep (fig10, table1)")
        .Text("radial_values", &O::radial_values, "radial cuts sweep (table1)")
        .Text("azimuth_values", &O::azimuth_values, "azimuth cuts sweep (table1)")
        .Text("axial_values", &O::axial_values, "axial cuts sweep (table1)")
        .Text("height_values", &O::height_values, "cylinder height sweep, m (table1)")
        .Text("orientation_hypotheses", &O::orientation_hypotheses,
              "numbers of hypotheses (orientation)")
        .Text("roc_split", &O::roc_split, "test split shown in the ROC figures")
        .Flag("plot", &O::plot, "draw roc.png with scripts/plot_roc.py (Debian python3-matplotlib)")
        .Text("detection_datasets", &O::detection_datasets,
              "detection: comma list of recordings <work_dir>/recordings/<name>")
        .Text("detection_methods", &O::detection_methods,
              "detection: comma list of scan, clusters, pcl-people-sc, pcl-people-cc, scan-linear, "
              "scan-cascade (the last two need detection_first_pass_dir)")
        .Text("detection_models_dir", &O::detection_models_dir,
              "detection: folder with cpc.svm(.xz) and spc.svm(.xz) (empty: the shipped models/)")
        .Real("detection_match_radius_m", &O::detection_match_radius_m, 0.01, 5.0,
              "detection: a detection matches a person within this floor distance (m, Hungarian)")
        .Real("detection_min_score", &O::detection_min_score, 0.0, 1.0,
              "detection: scan/clusters keep detections down to this score for the PR curves "
              "([eval] threshold decides P/R/F/MODA)")
        .Real("detection_pcl_threshold", &O::detection_pcl_threshold, -1e9, 1e9,
              "detection: PCL people's decision threshold (table2's max-F1 choice on train)")
        .Text("detection_single_datasets", &O::detection_single_datasets,
              "detection: of detection_datasets, those scored Kinect by Kinect, each view alone "
              "with the single-view model (single cameras; experiments/single_camera.h)")
        .Int("detection_single_min_points", &O::detection_single_min_points, 1, 1000000,
             "detection, single cameras: a person counts for a Kinect whose view holds this many "
             "readings in its footprint; one seen less is don't-care")
        .Text("detection_first_pass_dir", &O::detection_first_pass_dir,
              "detection: folder with linear cpc.svm(.xz) / spc.svm(.xz) for the methods "
              "scan-linear (the linear model alone) and scan-cascade (linear first pass, then the "
              "RBF on its survivors, [scan] first_pass_min_score)");
    return b;
  }();
  return *binding;
}

const std::vector<ExperimentEntry>& Experiments() {
  static const std::vector<ExperimentEntry> entries = {
      {"table1",
       "descriptor parameter sweep chosen on validation; test_hard/test_easy (Table 1, §3.1)",
       RunTable1},
      {"fig9", "ROC per cylinder radius (Fig. 9)", RunFig9},
      {"fig10", "ROC per polyhedron (Fig. 10)", RunFig10},
      {"fig11", "CPC vs Max-SPC vs SPC (Fig. 11, §3.2)", RunFig11},
      {"table2", "complex scenes: ours vs HOG, PCL people, ESF, VFH (Table 2, §3.3)", RunTable2},
      {"orientation", "frontal direction from 4, 8, 16 hypotheses (§3.4)", RunOrientation},
      {"detection", "people in whole recordings: scan, clusters, PCL people SC/CC",
       RunDetection},
  };
  return entries;
}

void RunExperiment(const std::string& name, const ExperimentContext& context) {
  if (name == "all") {
    for (const auto& entry : Experiments()) {
      ExperimentContext one = context;
      one.name = entry.name;
      one.out_dir = context.out_dir + "/" + entry.name;
      spdlog::info("experiment {} -> {}", entry.name, one.out_dir);
      entry.run(one);
    }
    return;
  }
  std::string known = "all";
  for (const auto& entry : Experiments()) {
    known += ", " + entry.name;
    if (entry.name == name) {
      entry.run(context);
      return;
    }
  }
  throw UsageError("cylhon experiment: unknown experiment '" + name + "' (known: " + known + ")");
}

}  // namespace cylhon
