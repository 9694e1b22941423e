// Table 1 and §3.1: sweep each descriptor parameter around the paper's best values (one at a time),
// choose each on a subject-disjoint validation split of the training data, then report the chosen
// configuration and the paper's on the test sets. The test sets are never used to choose anything.
#include <cmath>
#include <functional>

#include "core/log.h"
#include "experiments/pipeline.h"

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
      {"radius_m", SplitList(setup.experiment.radius_values)},
      {"polyhedron", SplitList(setup.experiment.polyhedra)},
      {"radial_cuts", SplitList(setup.experiment.radial_values)},
      {"azimuth_cuts", SplitList(setup.experiment.azimuth_values)},
      {"axial_cuts", SplitList(setup.experiment.axial_values)},
      {"height_m", SplitList(setup.experiment.height_values)},
  };

  // C and γ: one subject-grouped search on the fit part at the paper's configuration, reused.
  const SvmOptions svm = DefaultHyperParameters(setup);

  std::vector<MetricsRow> rows;
  Config chosen_config = context.config;  // the paper's values, replaced axis by axis by the best ones
  std::string chosen_text;
  SweepShard sweep(context);
  for (const Axis& axis : axes) {
    double best_auc = -1;
    std::string best_value = binding.FormatKey(setup.descriptor, axis.key);
    for (const std::string& value : axis.values) {
      if (!sweep.Owns()) continue;
      Config one = context.config;
      one.Set("descriptor." + axis.key + "=" + value);
      const double auc = ValidationAuc(setup, binding.Parse(one), svm, &rows, axis.key + "=" + value);
      if (auc > best_auc + 1e-12) {
        best_auc = auc;
        best_value = value;
      }
    }
    chosen_config.Set("descriptor." + axis.key + "=" + best_value);
    chosen_text += "| " + axis.key + " | " + binding.FormatKey(setup.descriptor, axis.key) + " | " +
                   best_value + " | " + Fixed3(best_auc) + " |\n";
  }
  if (!context.shard.IsWhole()) {  // the choice needs every point: the final run without --shard makes it
    WriteResults(context, setup, rows, {}, "", "");
    return;
  }
  const DescriptorOptions chosen = binding.Parse(chosen_config);

  // Final models on the whole training set; report on every test set.
  std::string test_table, verdict;
  for (const auto& [setting, options] :
       std::vector<std::pair<std::string, DescriptorOptions>>{{"chosen", chosen}, {"paper-table1", setup.descriptor}}) {
    const DescriptorSet train = SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, options), false);
    for (const std::string& split : SplitList(setup.experiment.test_datasets)) {
      const DescriptorSet test = SelectViews(CachedDescriptors(setup, split, options), false);
      const auto scores = TrainAndScore(setup, train, test, svm, "train|" + binding.Format(options));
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

  const std::string table =
      "# Table 1 — descriptor parameters (chosen on a subject-disjoint validation split of `" +
      setup.experiment.train_dataset + "`)\n\n"
      "Each parameter is swept with the others at the paper's values; the value with the best validation "
      "AUC is kept. C = " + std::to_string(svm.c) + ", γ = " + std::to_string(svm.gamma) +
      " (subject-grouped cross-validation on the fit part, at the paper's configuration).\n\n"
      "| parameter | paper | ours (chosen) | validation AUC |\n|---|---|---|---|\n" + chosen_text +
      "\n## Test sets (§3.1: the paper's hard set gives P 0.97, R 0.97, F 0.97)\n\n"
      "| split | configuration | paper P / R / F | ours P / R / F | ours AUC |\n|---|---|---|---|---|\n" +
      test_table + "\nTarget: F ≥ 0.97 on test_hard.\n\n" + verdict +
      "\nAll rows, with 95 % bootstrap intervals, are in metrics.csv (validation rows: the sweep).\n";
  WriteResults(context, setup, rows, {}, table, "");
}

}  // namespace cylhon
