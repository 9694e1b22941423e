// `cylhon sweep`: ablations over any config key of any stage, from a config file.
//
//   SweepPlan plan = PlanSweep(config, FullSchema());   // every axis value validated before any work
//   SweepRuns runs = RunSweepStages(plan, run_stage, shard);  // the stage graph, cached per node
//   WriteSweepResults(plan, out_dir);                    // metrics.csv, table.md, plot.png, run.ini
//
// A sweep is [sweep] axes over keys of the simulator (dataset, scene, platform, kinect,
// calibration_target), calibrate, reconstruct, descriptor (+ scan_negatives), svm and eval; several
// axes form a grid (or a zip). Each point runs the stage graph
//
//   simulate -> calibrate -> reconstruct -> describe -> train (train dataset) -> evaluate (each test set)
//
// (on recorded candidates, a candidates.h5 given as a dataset, only describe -> train -> evaluate:
// the store stands for its reconstruct node, keyed on its bytes; experiments/on_engine.h runs the
// paper's Fig. 9, 10 and 11 so), where every node is cached under <work_dir>/<stage>/<hash>: the hash
// of the node's own options, its inputs' hashes and the code version. A point that changes a
// descriptor key reuses the recordings and
// candidates; a simulator key re-simulates only the datasets it reaches. A node's record (node.ini) is
// written after its output is complete, so a killed sweep resumes at the first unfinished node; racing
// processes (a Slurm array) take a node's lock in turn and the second finds it done.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/run_options.h"

namespace cylhon {

enum class SweepCombine { kGrid, kZip };
enum class SimulatorAxesOn { kAll, kTest };

/// \brief [sweep]: what varies, on which datasets, compared how.
struct SweepOptions {
  std::vector<std::string> axis;  // "[train:|test:]section.key: v1, v2, ..." (repeatable)
  SweepCombine combine = SweepCombine::kGrid;
  std::string zipped;  // comma list of axes moving together inside the grid (e.g. error in ° and m)
  std::string train = "configs/datasets/train.ini";      // the training dataset's config (or .h5)
  std::string test = "configs/datasets/test_hard.ini";   // comma list of test dataset configs (or .h5)
  std::vector<std::string> train_set;  // "section.key=value" applied to the training dataset only
  std::vector<std::string> test_set;   // "section.key=value" applied to every test dataset
  SimulatorAxesOn simulator_axes_on = SimulatorAxesOn::kAll;  // test: train once, test at each point
  std::string methods = "cpc";         // comma list of cpc, spc, max-spc, esf, vfh
  std::string work_dir = "cache/sweeps";  // the node cache (shared by every sweep)
  std::string title;                   // table.md's heading ("" = the config file's name)
  bool plot = true;                    // plot.png with scripts/plot_sweep.py (matplotlib)
};
const OptionsBinding<SweepOptions>& SweepOptionsBinding();

/// \brief "section.key: values" sets the key in every dataset; "train:section.key: values" in the
/// training dataset only, "test:section.key: values" in the test datasets only (e.g. train on one
/// people library and test on another).
struct SweepAxis {
  std::string role;  // "", "train" or "test"
  std::string section, key;
  std::vector<std::string> values;
  std::string Key() const { return section + "." + key; }
  std::string Name() const { return role.empty() ? Key() : role + ":" + Key(); }
  bool Reaches(bool train_dataset) const { return role.empty() || (role == "train") == train_dataset; }
};

/// \brief One dataset of a point: its name (the file's stem) and whether it trains. Either simulated
/// from a dataset config, or recorded candidates adopted as they are (a candidates.h5 given as
/// [sweep] train or test: a user's own recordings, or make reproduce's): then only describe, train
/// and evaluate run on it, and an axis of an earlier stage reaching it is refused.
struct SweepDataset {
  std::string name;
  std::string config_path;  // the dataset config ("" for adopted candidates)
  std::string candidates;   // the adopted candidates.h5 ("" for a simulated dataset)
  std::string content;      // the adopted store's content hash (what its nodes are keyed on)
  bool train = false;
  bool Adopted() const { return !candidates.empty(); }
};

struct SweepPlan {
  SweepOptions options;
  std::vector<SweepAxis> axes;
  std::vector<int> group;  // per axis: axes of one group move together (zip), groups form a grid
  std::vector<std::vector<std::string>> points;  // per point, one value per axis
  std::vector<SweepDataset> datasets;             // the training dataset first
  std::vector<std::string> methods;               // "cpc", "spc", "max-spc", "esf", "vfh"
  Config base;        // the sweep config's other sections (defaults of every point)
  std::string source;  // the sweep config's file name(s), for table.md and run.ini
  std::string config_text;  // the effective config as text, for run.ini
  uint64_t seed = 1;
  int threads = 1;

  /// \brief "kinect.disparity_sigma_px=0.1, descriptor.radius_m=0.4".
  std::string PointLabel(size_t point) const;
  /// \brief The validated config of a dataset at a point: the dataset's file, the sweep's other
  /// sections, its role's train_set/test_set, then the point's axis values.
  Config PointConfig(size_t point, const SweepDataset& dataset) const;
  /// \brief Whether axis `i` sets its key in `dataset`'s config (its role; simulator_axes_on).
  bool AxisApplies(size_t i, const SweepDataset& dataset) const;
};

/// \brief Reads [sweep] and checks every axis (known section and key, each value accepted by its
/// key, a section some stage reads), the datasets' files and the methods; throws cylhon::Error naming
/// the file, the axis and the value otherwise, before any work.
SweepPlan PlanSweep(const Config& config, const Schema& schema);

/// \brief Runs one stage as `cylhon <args...>`, its output into `log_path`; throws cylhon::Error
/// when it fails.
using StageRunner =
    std::function<void(const std::vector<std::string>& args, const std::string& log_path)>;

/// \brief How many nodes of each stage ran and how many were found done.
struct SweepRuns {
  std::map<std::string, int> ran, cached;
  /// \brief "stage runs: simulate 2, ...; cached: describe 4, ..." (stages in graph order).
  std::string Summary() const;
};

/// \brief What a run would do, without running anything: the distinct nodes of every point still to
/// compute (`ran`) and already done (`cached`).
SweepRuns PendingNodes(const SweepPlan& plan);

/// \brief Computes (or finds cached) every node of the points this shard owns (point i belongs to
/// shard i mod N); the training nodes a point needs are computed by whichever shard needs them first.
SweepRuns RunSweepStages(const SweepPlan& plan, const StageRunner& run_stage, const Shard& shard);

/// \brief From the cached scores of every point: metrics.csv (one row per point × method × test
/// set, bootstrap intervals), table.md (the finding in a sentence, then the table), plot.png (each
/// metric against each axis, the interval as a band), cost.csv (each stage's measured wall time per
/// point), run.ini and commit.txt, into `out_dir`, each
/// written whole under a temporary name. Throws naming the first point whose nodes are not done.
void WriteSweepResults(const SweepPlan& plan, const std::string& out_dir);

}  // namespace cylhon
