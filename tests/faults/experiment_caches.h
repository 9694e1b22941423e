// The experiment caches on the clean run's candidates: <work_dir>/descriptors/tiny-<key>.h5 and
// <work_dir>/models/<key>.svm (+ .sum), filled and read through the experiments' own functions.
#pragma once

#include <cstdio>
#include <filesystem>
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
