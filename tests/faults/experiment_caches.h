// The experiment caches on the clean run's candidates: <work_dir>/descriptors/tiny-<key>.h5 and
// <work_dir>/models/<key>.svm (+ .sum), filled and read through the experiments' own functions;
// and the smallest `cylhon experiment` run on the same candidates.
#pragma once

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "experiments/pipeline.h"
#include "faults/fault_support.h"

namespace cylhon::faults {

inline ExperimentSetup CacheSetup(const std::string& work_dir) {
  ExperimentSetup setup;
  setup.experiment.work_dir = work_dir;
  setup.svm.grid_search = false;
  return setup;
}

/// \brief A work folder whose candidates/tiny.h5 is the clean run's candidates.
inline void PrepareWorkDir(const std::string& work_dir) {
  std::filesystem::create_directories(work_dir + "/candidates");
  std::filesystem::copy_file(CleanRun().Path("candidates.h5"), work_dir + "/candidates/tiny.h5",
                             std::filesystem::copy_options::overwrite_existing);
}

/// \brief Describes (cached), trains (cached) and scores; the scores as text, to compare runs.
inline std::string RunThroughCaches(const ExperimentSetup& setup) {
  const DescriptorSet rows = SelectViews(CachedDescriptors(setup, "tiny", setup.descriptor), false);
  std::string text;
  for (const CandidateScore& score : TrainAndScore(setup, rows, rows, setup.svm, "faults")) {
    char line[160];
    std::snprintf(line, sizeof(line), "%lld %d %.17g %.9g\n",
                  static_cast<long long>(score.candidate), score.view, score.score,
                  score.best_hypothesis_deg);
    text += score.sample_id + " " + line;
  }
  return text;
}

/// \brief `cylhon experiment orientation` on the clean run's candidates (train and test_hard are
/// both the tiny recording's): 4 hypotheses, one test set, grid search off (the tiny recording has
/// 3 subjects; a subject-grouped search needs 2 of each class in every fold). It fills every cache
/// an experiment has but the grid search's (same writer as the model's): <root>/work/descriptors/
/// (train and test_hard stores), <root>/work/models/ (a model and its .sum); then it writes
/// <root>/out/ (metrics.csv, run.ini, commit.txt, table.md). Nothing in them depends on time.
struct ExperimentRun {
  std::string root;

  std::string Command() const {
    return "experiment orientation --quiet --set experiment.work_dir=" + root + "/work" +
           " --set experiment.test_datasets=test_hard --set experiment.orientation_hypotheses=4" +
           " --set svm.grid_search=false --set eval.bootstrap_replicates=20 --out " + root + "/out";
  }
  /// \brief Names under `root` starting with it are inputs.
  static std::string InputPrefix() { return "work/candidates/"; }
  /// \brief Copies the candidates in, with the clean run's modification time: the cache keys name
  /// the candidates' path, size and time, so runs in the same root write the same names and bytes.
  void PrepareInputs() const {
    namespace fs = std::filesystem;
    fs::create_directories(root + "/work/candidates");
    const std::string source = CleanRun().Path("candidates.h5");
    for (const char* dataset : {"train", "test_hard"}) {
      const std::string target = root + "/work/candidates/" + dataset + ".h5";
      fs::copy_file(source, target, fs::copy_options::overwrite_existing);
      fs::last_write_time(target, fs::last_write_time(source));
    }
  }
  void RemoveOutputs() const {
    for (const char* folder : {"/work/descriptors", "/work/models", "/out"})
      std::filesystem::remove_all(root + folder);
  }
  /// \brief What it wrote: files under `root` but the inputs and logs, relative path -> bytes.
  std::map<std::string, std::string> Outputs() const {
    std::map<std::string, std::string> files;
    for (const auto& [name, bytes] : Snapshot(root)) {
      if (name.rfind(InputPrefix(), 0) != 0 && name.rfind("log", 0) != 0) files[name] = bytes;
    }
    return files;
  }
};

/// \brief The one file of `folder` whose name ends with `ending`.
inline std::string OnlyEntry(const std::string& folder, const std::string& ending) {
  std::string found;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().string();
    if (name.size() >= ending.size() &&
        name.compare(name.size() - ending.size(), ending.size(), ending) == 0) {
      if (!found.empty()) return "";  // more than one: the caller's check fails
      found = name;
    }
  }
  return found;
}

}  // namespace cylhon::faults
