// §3.4: the frontal direction is the hypothesis with the best score. For N = 4 (the paper), 8 and 16
// evenly spaced hypotheses, the share of humans estimated right, off by 180° and off by 90°.
#include "core/log.h"
#include "eval/orientation_metrics.h"
#include "experiments/pipeline.h"

namespace cylhon {

void RunOrientation(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const auto& binding = DescriptorOptionsBinding();
  const SvmOptions svm = DefaultHyperParameters(setup);

  std::vector<MetricsRow> rows;
  std::string table_rows, verdict;
  SweepShard sweep(context);
  for (const std::string& count_text : SplitCommaList(setup.experiment.orientation_hypotheses)) {
    if (!sweep.Owns()) continue;
    Config one = context.config;
    one.Set("descriptor.hypotheses=" + count_text);
    const DescriptorOptions options = binding.Parse(one);
    const DescriptorSet train = SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, options), false);
    for (const std::string& split : SplitCommaList(setup.experiment.test_datasets)) {
      const DescriptorSet test = SelectViews(CachedDescriptors(setup, split, options), false);
      const auto scores = TrainAndScore(setup, train, test, svm, "train|" + binding.Format(options));
      std::vector<double> estimate, truth;
      for (const auto& score : scores) {
        if (score.label != 1) continue;
        estimate.push_back(score.best_hypothesis_deg);
        truth.push_back(score.frontal_deg);
      }
      const OrientationSummary summary = SummariseOrientation(estimate, truth, options.hypotheses);
      MetricsRow row = Summarise(setup, scores, "cylhon", split, "hypotheses=" + count_text);
      AddOrientationColumns(summary, &row);
      rows.push_back(row);
      spdlog::info("orientation {} N={}: right {:.3f} off180 {:.3f} off90 {:.3f}", split, count_text,
                   summary.correct, summary.off180, summary.off90);
      if (options.hypotheses == 4) {
        verdict += "- " + split + ", 4 hypotheses: " + Fixed3(summary.correct) + " right" +
                   (summary.correct >= 0.9 ? " — meets the target (≥ 0.90)\n" : " — MISSES the target (≥ 0.90)\n");
      }
      table_rows += "| " + split + " | " + count_text + " | " + std::to_string(summary.count) + " | " +
                    Fixed3(summary.correct) + " | " + Fixed3(summary.off180) + " | " + Fixed3(summary.off90) +
                    " | " + Fixed3(summary.mean_abs_err_deg) + " |\n";
    }
  }
  const std::string table =
      "# §3.4 — orientation estimation\n\nThe paper, 4 hypotheses: 90 % right, 8 % off by 180°, 2 % off by 90°. "
      "Target: ≥ 90 % right with 4 hypotheses.\n\n"
      "| split | hypotheses | humans | right | off 180° | off 90° | mean abs error (deg) |\n"
      "|---|---|---|---|---|---|---|\n" + table_rows +
      "\n" + verdict + "\n'right' = the estimate is the hypothesis nearest the true front.\n";
  WriteResults(context, setup, rows, {}, table, "");
}

}  // namespace cylhon
