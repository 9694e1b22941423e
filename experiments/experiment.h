// The paper's experiments (DESIGN §4.5, §6): one file per table/figure, each composing the stage
// libraries (describe, classify, eval) over the candidate stores that reproduce.sh builds with the
// CLI (simulate -> calibrate -> reconstruct). `cylhon experiment NAME --out results/NAME`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/run_options.h"
#include "sweep/sweep.h"

namespace cylhon {

/// \brief [experiment]: where the inputs are, how models are chosen and what is reported.
struct ExperimentOptions {
  std::string work_dir = "cache/work";  // holds candidates/<dataset>.h5; descriptor/model caches
  std::string train_dataset = "train";  // training candidates (the validation split comes from it)
  std::string test_datasets = "test_hard,test_easy";  // comma list of test candidate sets
  double validation_fraction = 0.25;  // share of training subjects held out to choose parameters
  std::string radius_values = "0.3,0.4,0.5,0.6,0.7";  // fig9 / table1: cylinder radius sweep (m)
  std::string polyhedra = "tetrahedron,cube,octahedron,dodecahedron,icosahedron";  // fig10 / table1
  std::string radial_values = "3,5,7";            // table1: radial cuts sweep
  std::string azimuth_values = "4,8,12";          // table1: azimuth cuts sweep
  std::string axial_values = "4,8,12";            // table1: axial cuts sweep
  std::string height_values = "1.8,2.0,2.2";      // table1: cylinder height sweep (m)
  std::string orientation_hypotheses = "4,8,16";  // orientation: numbers of hypotheses tried
  std::string roc_split = "test_hard";  // the split the ROC figures show (fig9, fig10, fig11)
  bool plot = true;                     // draw roc.png with scripts/plot_roc.py (matplotlib)
  // detection: people found in whole recordings (<work_dir>/recordings/<dataset>)
  std::string detection_datasets = "crowd,scenes";  // comma list of recordings
  std::string detection_methods = "scan,clusters,pcl-people-sc,pcl-people-cc";  // what is compared
  std::string detection_models_dir;  // folder with cpc.svm(.xz) / spc.svm(.xz); "": the shipped
  double detection_match_radius_m = 0.3;  // a detection matches a person within this floor distance
  double detection_min_score = 0.05;      // scan/clusters keep detections down to this (PR curves);
                                          // [eval] threshold decides for P/R/F/MODA
  double detection_pcl_threshold = -1.52;  // PCL people's decision threshold (table2's, on train)
  std::string detection_single_datasets;   // of detection_datasets: each Kinect scored alone
  int detection_single_min_points = 300;   // ... a person counts for a Kinect seeing this many
  std::string detection_first_pass_dir;  // scan-linear / scan-cascade: the linear cpc/spc.svm(.xz)
                                         // ([scan] first_pass_min_score: what goes on to the RBF)
};
const OptionsBinding<ExperimentOptions>& ExperimentOptionsBinding();

/// \brief What an experiment gets from the CLI.
struct ExperimentContext {
  std::string name;
  std::string out_dir;      // results/<name>
  Config config;            // validated: [descriptor], [svm], [experiment], ...
  std::string config_text;  // for run.ini
  RunOptions run;
  Shard shard;  // sweep points this process computes (1/1: all)
  // Fig. 9 and Fig. 10 are sweeps of the engine (src/sweep): the schema its plan is checked
  // against, and how it runs a stage (`cylhon <stage>`, this executable).
  const Schema* schema = nullptr;
  StageRunner run_stage;
};

struct ExperimentEntry {
  std::string name;
  std::string summary;
  std::function<void(const ExperimentContext&)> run;
};

/// \brief Every experiment, in the order `all` runs them.
const std::vector<ExperimentEntry>& Experiments();
/// \brief Runs one experiment by name ("all" runs each into <out_dir>/../<name>); throws
/// cylhon::UsageError listing the names for an unknown one.
void RunExperiment(const std::string& name, const ExperimentContext& context);

// One function per paper table/figure (experiments/<name>.cpp).
void RunTable1(const ExperimentContext& context);
void RunFig9(const ExperimentContext& context);
void RunFig10(const ExperimentContext& context);
void RunFig11(const ExperimentContext& context);
void RunTable2(const ExperimentContext& context);
void RunOrientation(const ExperimentContext& context);
void RunDetection(const ExperimentContext& context);

}  // namespace cylhon
