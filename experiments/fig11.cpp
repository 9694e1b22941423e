// Fig. 11 (§3.2): the complete point cloud against single views. CPC: the fused cloud, model trained on
// CPC clouds. SPC: each Kinect's part of a candidate alone, model trained on single-view clouds (the
// Kinects pooled). Max-SPC: per candidate, the best of its Kinects' SPC scores.
#include "core/log.h"
#include "experiments/pipeline.h"

namespace cylhon {

void RunFig11(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const auto& binding = DescriptorOptionsBinding();
  const SvmOptions svm = DefaultHyperParameters(setup);

  DescriptorOptions options = setup.descriptor;
  options.views = DescribeViews::kAll;
  const DescriptorSet train_all = CachedDescriptors(setup, setup.experiment.train_dataset, options);
  const DescriptorSet train_cpc = SelectViews(train_all, false);
  const DescriptorSet train_spc = SelectViews(train_all, true);
  const std::string key = binding.Format(options);

  std::vector<MetricsRow> rows;
  std::vector<LabelledRoc> curves;
  for (const std::string& split : SplitList(setup.experiment.test_datasets)) {
    const DescriptorSet test_all = CachedDescriptors(setup, split, options);
    const auto cpc = TrainAndScore(setup, train_cpc, SelectViews(test_all, false), svm, "cpc|" + key);
    const auto spc = TrainAndScore(setup, train_spc, SelectViews(test_all, true), svm, "spc|" + key);
    const auto max_spc = MaxOverViews(spc);
    for (const auto& [method, scores] : std::vector<std::pair<std::string, std::vector<CandidateScore>>>{
             {"CPC", cpc}, {"Max-SPC", max_spc}, {"SPC", spc}}) {
      rows.push_back(Summarise(setup, scores, method, split, "views"));
      spdlog::info("fig11 {} {}: AUC {:.4f} F {:.3f}", split, method, rows.back().auc, rows.back().f1);
      if (split == setup.experiment.roc_split) curves.push_back(Roc(scores, method, split, "views"));
    }
  }
  std::string verdict;
  for (const std::string& split : SplitList(setup.experiment.test_datasets)) {
    double cpc = 0, max_spc = 0, spc = 0;
    for (const auto& row : rows) {
      if (row.split != split) continue;
      (row.method == "CPC" ? cpc : row.method == "Max-SPC" ? max_spc : spc) = row.auc;
    }
    const bool ordered = cpc >= max_spc && max_spc >= spc;
    verdict += "- " + split + ": AUC CPC " + Fixed3(cpc) + ", Max-SPC " + Fixed3(max_spc) + ", SPC " +
               Fixed3(spc) + (ordered ? " — the paper's ordering holds\n" : " — the paper's ordering is NOT met\n");
  }
  const std::string table =
      "# Fig. 11 — complete vs single point clouds\n\nThe paper: CPC > Max-SPC > SPC (ROC); a single view "
      "decreases the performance significantly.\n\n" + verdict + "\n" + MetricsMarkdown(rows) +
      "\nROC curves (" + setup.experiment.roc_split + "): roc.png; intervals in metrics.csv.\n";
  WriteResults(context, setup, rows, curves, table, "Fig. 11 — CPC vs Max-SPC vs SPC (" + setup.experiment.roc_split + ")");
}

}  // namespace cylhon
