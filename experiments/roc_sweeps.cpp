// Fig. 9 (ROC per cylinder radius) and Fig. 10 (ROC per polyhedron): sweeps of the engine
// (src/sweep) over one [descriptor] key, on the recorded candidates of the train and test datasets
// (adopted: describe, train and evaluate only) with the C, γ chosen once at the paper's
// configuration: one model per value, trained on the whole training set, scored on the test sets.
// The engine's nodes (<work_dir>/nodes) hold the descriptors, models and scores; this file reads
// the scores back. The paper's best value (the configured [descriptor] one, Table 1) is compared
// with each other value on the same candidates (verdicts.csv), and its metrics are broken down by
// pose and visibility.
#include <map>

#include "core/log.h"
#include "experiments/breakdowns.h"
#include "experiments/on_engine.h"
#include "experiments/verdicts.h"

namespace cylhon {
namespace {

void RunRocSweep(const ExperimentContext& context, const std::string& key,
                 const std::string& values_text, const std::string& title,
                 const std::string& paper_note, const std::string& claim_prefix) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const auto& binding = DescriptorOptionsBinding();
  GridChoice grid;
  const SvmOptions svm = DefaultHyperParameters(setup, &grid);
  const std::string paper_value = binding.FormatKey(setup.descriptor, key);
  const std::vector<std::string> splits = SplitCommaList(setup.experiment.test_datasets);
  std::vector<DifficultyLabels> labels;
  for (const std::string& split : splits)
    labels.push_back(ReadDifficultyLabels(setup.experiment, split));

  // Each point's describe, train and evaluate nodes, computed (or found done) by the engine; a
  // shard computes its points and writes nothing.
  const SweepPlan plan = PlanOnEngine(context, setup, "descriptor." + key + ": " + values_text, "cpc", svm);
  if (!RunOnEngine(context, plan)) return;

  std::vector<MetricsRow> rows, breakdown_rows;
  std::vector<LabelledRoc> curves;
  // value (as [descriptor] formats it) -> split -> scores; values in sweep order
  std::map<std::string, std::map<std::string, std::vector<CandidateScore>>> scores_of;
  std::vector<std::string> swept;
  for (size_t point = 0; point < plan.points.size(); ++point) {
    const std::string& value = plan.points[point][0];
    Config one = context.config;
    one.Set("descriptor." + key + "=" + value);
    const DescriptorOptions options = binding.Parse(one);
    for (size_t s = 0; s < splits.size(); ++s) {
      const std::string& split = splits[s];
      const auto scores = EngineScores(plan, point, "cpc", split);
      const std::string setting = key + "=" + value;
      rows.push_back(Summarise(setup, scores, "cylhon", split, setting));
      spdlog::info("{} {} {}: AUC {:.4f} F {:.3f}", context.name, split, setting, rows.back().auc,
                   rows.back().f1);
      if (split == setup.experiment.roc_split)
        curves.push_back(Roc(scores, "cylhon", split, setting));
      const auto broken_down = BreakdownRows(setup, scores, labels[s], "cylhon", split, setting);
      breakdown_rows.insert(breakdown_rows.end(), broken_down.begin(), broken_down.end());
      scores_of[binding.FormatKey(options, key)][split] = scores;
    }
    swept.push_back(binding.FormatKey(options, key));
  }
  rows.insert(rows.end(), breakdown_rows.begin(), breakdown_rows.end());

  // The paper's value against each other value, on the same candidates of each test split.
  std::vector<ClaimVerdict> verdicts;
  std::string verdict_text;
  if (scores_of.count(paper_value)) {
    for (const std::string& split : splits) {
      for (const std::string& value : swept) {
        if (value == paper_value) continue;
        const ComparedMethod better{key + "=" + paper_value, &scores_of[paper_value][split],
                                    setup.eval.threshold};
        const ComparedMethod worse{key + "=" + value, &scores_of[value][split],
                                   setup.eval.threshold};
        const auto pair = CompareOnSameCandidates(setup, claim_prefix + paper_value + " > " + value,
                                                  split, better, worse);
        verdicts.insert(verdicts.end(), pair.begin(), pair.end());
      }
    }
    verdict_text = VerdictsMarkdown(verdicts, setup);
  } else {
    verdict_text = "No verdict: the paper's value " + key + " = " + paper_value +
                   " is not among the swept values.\n";
  }
  std::vector<BreakdownColumn> columns;
  for (const std::string& split : splits)
    columns.push_back({"cylhon", split, key + "=" + paper_value, split});
  const std::string table = "# " + title + "\n\n" + paper_note + " C, γ: " + grid.Describe() +
                            ".\n\n" + MetricsMarkdown(rows) + "\n" + verdict_text + "\n" +
                            "Breakdown at the paper's " + key + " = " + paper_value + ".\n\n" +
                            BreakdownMarkdown(rows, columns, labels) + "\nROC curves (" +
                            setup.experiment.roc_split +
                            "): roc.png, points in roc.csv; "
                            "95 % bootstrap intervals in metrics.csv.\n";
  WriteResults(context, setup, rows, curves, table,
               title + " (" + setup.experiment.roc_split + ")");
  WriteVerdicts(context, setup, verdicts);
}

}  // namespace

void RunFig9(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  RunRocSweep(
      context, "radius_m", setup.experiment.radius_values, "Fig. 9 — ROC per cylinder radius",
      "The paper (Fig. 9) finds R = 0.5 m best (Table 1); the verdicts compare the configured "
      "[descriptor] radius_m (the paper's) with each other radius.",
      "R = ");
}

void RunFig10(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  RunRocSweep(context, "polyhedron", setup.experiment.polyhedra, "Fig. 10 — ROC per polyhedron",
              "The paper (Fig. 10) finds the octahedron best (Table 1); the verdicts compare the "
              "configured [descriptor] polyhedron (the paper's) with each other polyhedron.",
              "");
}

}  // namespace cylhon
