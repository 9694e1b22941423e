// Fig. 11 (§3.2): the complete point cloud against single views. CPC: the fused cloud, model
// trained on CPC clouds. SPC: each Kinect's part of a candidate alone, model trained on single-view
// clouds (the Kinects pooled). Max-SPC: per candidate, the best of its Kinects' SPC scores. The
// paper's ordering CPC > Max-SPC > SPC is tested pair by pair on the same people and objects
// (verdicts.csv). A sweep of the engine without an axis: its methods cpc, spc and max-spc on the
// recorded candidates (experiments/on_engine.h).
#include "core/log.h"
#include "experiments/breakdowns.h"
#include "experiments/on_engine.h"
#include "experiments/verdicts.h"

namespace cylhon {

void RunFig11(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  GridChoice grid;
  const SvmOptions svm = DefaultHyperParameters(setup, &grid);
  const SweepPlan plan = PlanOnEngine(context, setup, "", "cpc, spc, max-spc", svm);
  if (!RunOnEngine(context, plan)) return;
  const std::vector<std::string> splits = SplitCommaList(setup.experiment.test_datasets);

  std::vector<MetricsRow> rows, breakdown_rows;
  std::vector<LabelledRoc> curves;
  std::vector<ClaimVerdict> verdicts;
  std::vector<DifficultyLabels> labels;
  for (const std::string& split : splits) {
    labels.push_back(ReadDifficultyLabels(setup.experiment, split));
    const auto cpc = EngineScores(plan, 0, "cpc", split);
    const auto spc = EngineScores(plan, 0, "single", split);
    const auto max_spc = MaxOverViews(spc);
    for (const auto& [method, scores] :
         std::vector<std::pair<std::string, std::vector<CandidateScore>>>{
             {"CPC", cpc}, {"Max-SPC", max_spc}, {"SPC", spc}}) {
      rows.push_back(Summarise(setup, scores, method, split, "views"));
      spdlog::info("fig11 {} {}: AUC {:.4f} F {:.3f}", split, method, rows.back().auc,
                   rows.back().f1);
      if (split == setup.experiment.roc_split)
        curves.push_back(Roc(scores, method, split, "views"));
      const auto broken_down = BreakdownRows(setup, scores, labels.back(), method, split, "views");
      breakdown_rows.insert(breakdown_rows.end(), broken_down.begin(), broken_down.end());
    }
    // Each adjacent pair of the paper's ordering, and its two ends.
    const double threshold = setup.eval.threshold;
    const ComparedMethod cpc_method{"CPC", &cpc, threshold},
        max_method{"Max-SPC", &max_spc, threshold}, spc_method{"SPC", &spc, threshold};
    for (const auto& [better, worse] :
         {std::make_pair(cpc_method, max_method), std::make_pair(max_method, spc_method),
          std::make_pair(cpc_method, spc_method)}) {
      const auto pair =
          CompareOnSameClusters(setup, better.name + " > " + worse.name, split, better, worse);
      verdicts.insert(verdicts.end(), pair.begin(), pair.end());
    }
  }
  rows.insert(rows.end(), breakdown_rows.begin(), breakdown_rows.end());
  std::vector<BreakdownColumn> columns;
  for (const char* method : {"CPC", "Max-SPC", "SPC"})
    columns.push_back({method, setup.experiment.roc_split, "views", method});
  const std::string table =
      "# Fig. 11 — complete vs single point clouds\n\nThe paper: CPC > Max-SPC > SPC (ROC); a "
      "single view "
      "decreases the performance significantly. C, γ: " +
      grid.Describe() + ".\n\n" + MetricsMarkdown(rows) + "\n" + VerdictsMarkdown(verdicts, setup) +
      "\nBreakdown on " + setup.experiment.roc_split +
      " (SPC: people = Kinect views of people).\n\n" + BreakdownMarkdown(rows, columns, labels) +
      "\nROC curves (" + setup.experiment.roc_split + "): roc.png; intervals in metrics.csv.\n";
  WriteResults(context, setup, rows, curves, table,
               "Fig. 11 — CPC vs Max-SPC vs SPC (" + setup.experiment.roc_split + ")");
  WriteVerdicts(context, setup, verdicts);
}

}  // namespace cylhon
