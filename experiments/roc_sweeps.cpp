// Fig. 9 (ROC per cylinder radius) and Fig. 10 (ROC per polyhedron): one model per value, trained on the
// whole training set with the C, γ chosen once at the paper's configuration, scored on the test sets.
#include "core/log.h"
#include "experiments/pipeline.h"

namespace cylhon {
namespace {

void RunRocSweep(const ExperimentContext& context, const std::string& key, const std::string& values_text,
                 const std::string& title, const std::string& paper_note) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const auto& binding = DescriptorOptionsBinding();
  const SvmOptions svm = DefaultHyperParameters(setup);

  std::vector<MetricsRow> rows;
  std::vector<LabelledRoc> curves;
  SweepShard sweep(context);
  for (const std::string& value : SplitList(values_text)) {
    if (!sweep.Owns()) continue;
    Config one = context.config;
    one.Set("descriptor." + key + "=" + value);
    const DescriptorOptions options = binding.Parse(one);
    const DescriptorSet train = SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, options), false);
    for (const std::string& split : SplitList(setup.experiment.test_datasets)) {
      const DescriptorSet test = SelectViews(CachedDescriptors(setup, split, options), false);
      const auto scores = TrainAndScore(setup, train, test, svm, "train|" + binding.Format(options));
      const std::string setting = key + "=" + value;
      rows.push_back(Summarise(setup, scores, "cylhon", split, setting));
      spdlog::info("{} {} {}: AUC {:.4f} F {:.3f}", context.name, split, setting, rows.back().auc, rows.back().f1);
      if (split == setup.experiment.roc_split) curves.push_back(Roc(scores, "cylhon", split, setting));
    }
  }
  const std::string table = "# " + title + "\n\n" + paper_note + "\n\n" + MetricsMarkdown(rows) +
                            "\nROC curves (" + setup.experiment.roc_split + "): roc.png, points in roc.csv; "
                            "95 % bootstrap intervals in metrics.csv.\n";
  WriteResults(context, setup, rows, curves, table, title + " (" + setup.experiment.roc_split + ")");
}

}  // namespace

void RunFig9(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  RunRocSweep(context, "radius_m", setup.experiment.radius_values, "Fig. 9 — ROC per cylinder radius",
              "The paper (Fig. 9) finds R = 0.5 m best (Table 1).");
}

void RunFig10(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  RunRocSweep(context, "polyhedron", setup.experiment.polyhedra, "Fig. 10 — ROC per polyhedron",
              "The paper (Fig. 10) finds the octahedron best (Table 1).");
}

}  // namespace cylhon
