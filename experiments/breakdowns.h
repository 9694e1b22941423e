// Metrics by pose family and visibility bin: every experiment that reports detection
// metrics adds, for each (method, split, setting), one metrics.csv row per breakdown subset — the
// people of one pose family or visibility bin plus ALL negatives (eval/breakdown.h) — and a compact
// table of its main setting in table.md. The groups come from the labels.csv of the dataset's
// recording; recordings made before the `pose` / `visible_fraction` columns get no breakdown and a
// line saying so.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiments/pipeline.h"
#include "io/recording.h"

namespace cylhon {

/// \brief The difficulty labels of one dataset's people, by (sample_id, subject).
struct DifficultyLabels {
  std::string dataset;
  std::string source;           // the labels.csv read ("" when none was found)
  bool has_pose = false;        // some person's row has a pose
  bool has_visibility = false;  // some person's row has a measured visible_fraction
  std::map<std::pair<std::string, std::string>, FrameLabel> people;
  /// \brief Why a dimension is skipped ("" when both are there): for table.md.
  std::string Missing() const;
};

/// \brief labels.csv of the recording `dataset`'s candidates came from: the candidate store's
/// source_recording attribute when its labels.csv exists, else <work_dir>/recordings/<dataset>;
/// empty labels (source "") when neither exists. Never throws for a missing recording.
DifficultyLabels ReadDifficultyLabels(const ExperimentOptions& options, const std::string& dataset);

/// \brief One row per breakdown subset of `scores` (labelled items; remnants left out), each as
/// Summarise() with the columns breakdown ("pose" / "visibility"), group and people (its persons);
/// method, split and setting as given. Nothing for a dimension the labels lack.
std::vector<MetricsRow> BreakdownRows(const ExperimentSetup& setup,
                                      const std::vector<CandidateScore>& scores,
                                      const DifficultyLabels& labels, const std::string& method,
                                      const std::string& split, const std::string& setting);

/// \brief One column of the table.md breakdown: the rows of (method, split, setting).
struct BreakdownColumn {
  std::string method, split, setting;
  std::string title;  // column header
};

/// \brief A markdown table: one line per (breakdown, group) found in the columns' rows, and per
/// column the people, F and AUC of that subset; then the bins and the definition, and a line for
/// each dataset whose labels lack a dimension.
std::string BreakdownMarkdown(const std::vector<MetricsRow>& rows,
                              const std::vector<BreakdownColumn>& columns,
                              const std::vector<DifficultyLabels>& labels);

}  // namespace cylhon
