// cylhon evaluate --model FILE --descriptors FILE --out scores.h5: scores every candidate (the best
// P(human) over its hypotheses, paper §2.3), prints P/R/F and AUC with bootstrap intervals and the
// orientation metrics (§3.4) on stdout, writes scores.h5. Refuses descriptors of another layout than
// the model's (model.svm.descriptors). Owns [eval].
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "classify/candidate_scores.h"
#include "classify/model_descriptors.h"
#include "classify/scores_store.h"
#include "classify/svm_model.h"
#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "eval/eval_options.h"
#include "eval/metrics.h"
#include "eval/orientation_metrics.h"
#include "io/stores.h"

namespace cylhon::cli {
namespace {

// Prints one group's metrics: remnants (label -1) count as not human.
void PrintGroup(const std::string& name, const std::vector<CandidateScore>& scores,
                const EvalOptions& options, uint64_t seed) {
  if (scores.empty()) return;
  std::vector<double> values;
  std::vector<bool> is_human;
  std::vector<double> estimate_deg, truth_deg;
  int hypotheses = 0, remnants = 0;
  for (const CandidateScore& score : scores) {
    values.push_back(score.score);
    is_human.push_back(score.label == 1);
    remnants += score.label == -1 ? 1 : 0;
    if (score.label == 1) {
      estimate_deg.push_back(score.best_hypothesis_deg);
      truth_deg.push_back(score.frontal_deg);
      hypotheses = std::max(hypotheses, score.hypotheses);
    }
  }
  const ClassificationSummary summary =
      SummariseClassification(values, is_human, options.threshold, options.bootstrap_replicates,
                              seed, options.interval_level);
  const int humans = static_cast<int>(std::count(is_human.begin(), is_human.end(), true));
  std::printf(
      "%s: %d candidates (%d human, %d object, %d remnant counted as not human), threshold %.3g\n",
      name.c_str(), static_cast<int>(scores.size()), humans,
      static_cast<int>(scores.size()) - humans - remnants, remnants, options.threshold);
  std::printf("  TP %lld  FP %lld  TN %lld  FN %lld\n",
              static_cast<long long>(summary.confusion.true_positives),
              static_cast<long long>(summary.confusion.false_positives),
              static_cast<long long>(summary.confusion.true_negatives),
              static_cast<long long>(summary.confusion.false_negatives));
  const int percent = static_cast<int>(options.interval_level * 100.0 + 0.5);
  auto line = [&](const char* label, const Interval& interval) {
    std::printf("  %-9s %.4f  [%.4f, %.4f] (%d %% bootstrap, %d resamples)\n", label,
                interval.value, interval.low, interval.high, percent, options.bootstrap_replicates);
  };
  line("precision", summary.precision);
  line("recall", summary.recall);
  line("F", summary.f1);
  line("AUC", summary.auc);
  if (hypotheses > 0) {
    const OrientationSummary orientation =
        SummariseOrientation(estimate_deg, truth_deg, hypotheses);
    std::printf(
        "  orientation (%d hypotheses, %d humans): right %.1f %%, off by 180° %.1f %%, off by 90° "
        "%.1f %%, other %.1f %%, mean |error| %.1f°\n",
        hypotheses, orientation.count, 100.0 * orientation.correct, 100.0 * orientation.off180,
        100.0 * orientation.off90, 100.0 * orientation.other, orientation.mean_abs_err_deg);
  }
}

// Refuses descriptors whose layout is not the one the model was trained on (model_descriptors.h);
// a model from elsewhere (no layout file) gets the one check its support vectors allow.
void CheckDescriptorsFitModel(const SvmModel& model, const std::string& model_path,
                              const DescriptorSet& set, const std::string& descriptors_path) {
  const std::string layout_path = ModelLayoutPath(model_path);
  if (std::filesystem::exists(layout_path)) {
    CheckSameLayout(DescriptorLayout(set), ParseModelLayout(ReadTextFile(layout_path), layout_path),
                    descriptors_path, layout_path);
    return;
  }
  spdlog::warn("evaluate: {} has no {} (not written by cylhon train): only the dimension is checked",
               model_path, layout_path);
  if (model.max_feature_index() > set.dimension) {
    throw Error(descriptors_path + ": dimension " + std::to_string(set.dimension) + " but " + model_path +
                " uses feature " + std::to_string(model.max_feature_index()));
  }
}

int RunEvaluate(const CommandContext& context) {
  const std::string model_path = RequiredArg(context, "model");
  const std::string descriptors_path = RequiredArg(context, "descriptors");
  const std::string scores_path = RequiredArg(context, "out");
  const EvalOptions options = EvalOptionsBinding().Parse(context.config);

  const SvmModel model = SvmModel::Load(model_path);
  const DescriptorSet set = ReadDescriptors(descriptors_path);
  CheckDescriptorsFitModel(model, model_path, set, descriptors_path);
  spdlog::info("evaluate: {} rows of dimension {} from {}", set.rows(), set.dimension,
               descriptors_path);
  const std::vector<CandidateScore> scores =
      ScoreCandidates(set, ScoreRows(model, set, context.run.threads));
  if (scores.empty()) throw Error(descriptors_path + ": no hypothesis rows to score");

  ScoreSet store;
  store.scores = scores;
  store.attributes["model"] = model_path;
  store.attributes["descriptors"] = descriptors_path;
  store.attributes["eval_options"] = EvalOptionsBinding().Format(options);
  store.attributes["config"] = context.config_text;
  WriteScores(scores_path, store);

  std::vector<CandidateScore> cpc, spc;
  for (const CandidateScore& score : scores) (score.view < 0 ? cpc : spc).push_back(score);
  const uint64_t seed = static_cast<uint64_t>(context.run.seed);
  PrintGroup("CPC", cpc, options, SeedFor(seed, "evaluate/CPC"));
  PrintGroup("SPC", spc, options, SeedFor(seed, "evaluate/SPC"));
  PrintGroup("Max-SPC", MaxOverViews(spc), options, SeedFor(seed, "evaluate/Max-SPC"));
  std::printf("scores -> %s\n", scores_path.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"evaluate",
                     "score descriptors with a model; print P/R/F and AUC (scores.h5)",
                     "cylhon evaluate --model FILE --descriptors FILE --out scores.h5",
                     [](po::options_description& options) {
                       options.add_options()("model", po::value<std::string>(),
                                             "libsvm model from cylhon train")(
                           "descriptors", po::value<std::string>(), "descriptors.h5 to score")(
                           "out", po::value<std::string>(), "scores.h5 to write");
                     },
                     {},
                     false,
                     RunEvaluate}) &&
    RegisterSection(EvalOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
