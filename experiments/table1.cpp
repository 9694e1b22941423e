// Table 1 and §3.1: sweep each descriptor parameter around the paper's best values (one at a time),
// choose each on a subject-disjoint validation split of the training data, then report the chosen
// configuration and the paper's on the test sets. The test sets are never used to choose anything.
// Validation AUCs equal to 1e-4 are a tie, broken in favour of the paper's value (ChooseSweepValue);
// the test rows are also broken down by pose family and visibility bin (breakdowns.h).
#include <cmath>
#include <functional>

#include "core/log.h"
#include "experiments/breakdowns.h"

namespace cylhon {
namespace {

struct Axis {
  std::string key;                 // [descriptor] key
  std::vector<std::string> values; // swept values (text, as in the config)
};

double ValidationAuc(const ExperimentSetup& setup, const DescriptorOptions& options,
                     const SvmOptions& svm, std::vector<MetricsRow>* rows, const std::string& setting) {
  const DescriptorSet all = SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, options), false);
  const DescriptorSet fit = SubjectSplit(all, setup.experiment.validation_fraction, setup.seed, false);
  const DescriptorSet validation = SubjectSplit(all, setup.experiment.validation_fraction, setup.seed, true);
  // Choosing parameters needs a ranking only: no probability model (5x cheaper to train).
  SvmOptions ranking_svm = svm;
  ranking_svm.probability = false;
  const auto scores = TrainAndScore(setup, fit, validation, ranking_svm,
                                    "table1-fit|" + DescriptorOptionsBinding().Format(options));
  MetricsRow row = Summarise(setup, scores, "cylhon", "validation", setting);
  rows->push_back(row);
  spdlog::info("table1 validation {}: AUC {:.4f} F {:.3f}", setting, row.auc, row.f1);
  return row.auc;
}

}  // namespace

void RunTable1(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const auto& binding = DescriptorOptionsBinding();
  const std::vector<Axis> axes = {
      {"radius_m", SplitCommaList(setup.experiment.radius_values)},
      {"polyhedron", SplitCommaList(setup.experiment.polyhedra)},
      {"radial_cuts", SplitCommaList(setup.experiment.radial_values)},
      {"azimuth_cuts", SplitCommaList(setup.experiment.azimuth_values)},
      {"axial_cuts", SplitCommaList(setup.experiment.axial_values)},
      {"height_m", SplitCommaList(setup.experiment.height_values)},
  };

  // C and γ: one subject-grouped search on the fit part at the paper's configuration, reused.
  GridChoice grid;
  const SvmOptions svm = DefaultHyperParameters(setup, &grid);

  std::vector<MetricsRow> rows;
  Config chosen_config = context.config;  // the paper's values, replaced axis by axis by the best ones
  std::string chosen_text;
  SweepShard sweep(context);
  bool any_tie = false;
  for (const Axis& axis : axes) {
    const std::string paper_value = binding.FormatKey(setup.descriptor, axis.key);
    std::vector<std::string> values;     // the values this process computed, as the config lists them
    std::vector<std::string> formatted;  // the same as [descriptor] formats them, to find the paper's
    std::vector<double> aucs;
    for (const std::string& value : axis.values) {
      if (!sweep.Owns()) continue;
      Config one = context.config;
      one.Set("descriptor." + axis.key + "=" + value);
      const DescriptorOptions options = binding.Parse(one);
      aucs.push_back(ValidationAuc(setup, options, svm, &rows, axis.key + "=" + value));
      values.push_back(value);
      formatted.push_back(binding.FormatKey(options, axis.key));
    }
    const SweepChoice choice = ChooseSweepValue(aucs, formatted, paper_value);
    if (choice.index < 0) continue;  // a shard that owns no point of this axis
    const std::string& best_value = values[choice.index];
    std::string tie_text = "—";
    if (choice.tied.size() > 1) {
      any_tie = true;
      tie_text.clear();
      for (size_t i : choice.tied) tie_text += (tie_text.empty() ? "" : ", ") + values[i];
      tie_text += choice.paper_among_tied ? " → the paper's" : " → the first listed";
    }
    chosen_config.Set("descriptor." + axis.key + "=" + best_value);
    chosen_text += "| " + axis.key + " | " + paper_value + " | " + best_value + " | " +
                   Fixed3(aucs[choice.index]) + " | " + tie_text + " |\n";
  }
  if (!context.shard.IsWhole()) {  // the choice needs every point: the final run without --shard makes it
    WriteResults(context, setup, rows, {}, "", "");
    return;
  }
  const DescriptorOptions chosen = binding.Parse(chosen_config);

  // Final models on the whole training set; report on every test set.
  std::string test_table, verdict;
  std::vector<MetricsRow> breakdown_rows;
  std::vector<DifficultyLabels> labels;
  for (const std::string& split : SplitCommaList(setup.experiment.test_datasets))
    labels.push_back(ReadDifficultyLabels(setup.experiment, split));
  for (const auto& [setting, options] :
       std::vector<std::pair<std::string, DescriptorOptions>>{{"chosen", chosen}, {"paper-table1", setup.descriptor}}) {
    const DescriptorSet train = SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, options), false);
    const std::vector<std::string> splits = SplitCommaList(setup.experiment.test_datasets);
    for (size_t s = 0; s < splits.size(); ++s) {
      const std::string& split = splits[s];
      const DescriptorSet test = SelectViews(CachedDescriptors(setup, split, options), false);
      const auto scores = TrainAndScore(setup, train, test, svm, "train|" + binding.Format(options));
      const auto broken_down = BreakdownRows(setup, scores, labels[s], "cylhon", split, setting);
      breakdown_rows.insert(breakdown_rows.end(), broken_down.begin(), broken_down.end());
      rows.push_back(Summarise(setup, scores, "cylhon", split, setting));
      const MetricsRow& row = rows.back();
      if (split == "test_hard") {
        verdict += "- test_hard, " + setting + ": F = " + Fixed3(row.f1) +
                   (row.f1 >= 0.97 ? " — meets the target F ≥ 0.97\n" : " — MISSES the target F ≥ 0.97\n");
      }
      test_table += "| " + split + " | " + setting + " | 0.97 / 0.97 / 0.97 | " + Fixed3(row.precision) +
                    " / " + Fixed3(row.recall) + " / " + Fixed3(row.f1) + " | " + Fixed3(row.auc) + " |\n";
    }
  }

  rows.insert(rows.end(), breakdown_rows.begin(), breakdown_rows.end());
  std::vector<BreakdownColumn> columns;
  for (const std::string& split : SplitCommaList(setup.experiment.test_datasets))
    columns.push_back({"cylhon", split, "paper-table1", split});
  const std::string table =
      "# Table 1 — descriptor parameters (chosen on a subject-disjoint validation split of `" +
      setup.experiment.train_dataset + "`)\n\n"
      "Each parameter is swept with the others at the paper's values; the value with the best validation "
      "AUC is kept; AUCs equal when rounded to " + TieToleranceText() + " are a tie, which goes to "
      "the paper's value when it is among the tied, else to the first value listed (" +
      (any_tie ? "ties occurred: see the last column" : "no tie occurred") + "). C = " +
      std::to_string(svm.c) + ", γ = " + std::to_string(svm.gamma) +
      " (subject-grouped cross-validation on the fit part, at the paper's configuration; " +
      grid.Describe() + ").\n\n"
      "| parameter | paper | ours (chosen) | validation AUC | tied values → choice |\n"
      "|---|---|---|---|---|\n" + chosen_text +
      "\n## Test sets (§3.1: the paper's hard set gives P 0.97, R 0.97, F 0.97)\n\n"
      "| split | configuration | paper P / R / F | ours P / R / F | ours AUC |\n|---|---|---|---|---|\n" +
      test_table + "\nTarget: F ≥ 0.97 on test_hard.\n\n" + verdict +
      "\nAll rows, with 95 % bootstrap intervals, are in metrics.csv (validation rows: the sweep).\n\n"
      "Breakdown of the paper's configuration (paper-table1).\n\n" +
      BreakdownMarkdown(rows, columns, labels);
  WriteResults(context, setup, rows, {}, table, "");
}

}  // namespace cylhon
