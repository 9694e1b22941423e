// The shared steps of the experiments: cached descriptors, subject-disjoint validation split,
// cached models, scoring and the result files. Descriptors and models are cached under
// <work_dir> by a hash of everything that determines them, so rerunning a sweep recomputes nothing.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "classify/candidate_scores.h"
#include "core/text.h"
#include "classify/svm_options.h"
#include "descriptor/descriptor.h"
#include "eval/eval_options.h"
#include "eval/result_writers.h"
#include "experiments/experiment.h"
#include "io/stores.h"

namespace cylhon {

/// \brief The options every experiment starts from: [experiment], [descriptor], [svm], [eval].
struct ExperimentSetup {
  ExperimentOptions experiment;
  EvalOptions eval;
  DescriptorOptions descriptor;
  SvmOptions svm;
  uint64_t seed = 1;
  int threads = 1;
  static ExperimentSetup From(const ExperimentContext& context);
};

/// \brief <work_dir>/candidates/<dataset>.h5; throws naming it (and how to make it) when absent.
std::string CandidatesPath(const ExperimentOptions& options, const std::string& dataset);

/// \brief The descriptors of a dataset's candidates under `options`, from the cache when present.
DescriptorSet CachedDescriptors(const ExperimentSetup& setup, const std::string& dataset,
                                const DescriptorOptions& options);

/// \brief Rows of `set` whose subject is (validation = true) or is not in the validation subjects:
/// a subject-disjoint split of the training data chosen by a hash of the subject id and the seed.
DescriptorSet SubjectSplit(const DescriptorSet& set, double validation_fraction, uint64_t seed,
                           bool validation);
/// \brief Only rows of the given views (-1 CPC; >= 1 single views when `single` is true).
DescriptorSet SelectViews(const DescriptorSet& set, bool single);

/// \brief How the grid search chose C and γ, for table.md.
struct GridChoice {
  bool searched = false;   // false: [svm] grid_search off, C and γ as configured
  double criterion = NAN;  // the chosen point's cross-validated criterion
  int tied = 1;            // grid points tied for the best within kCriterionTieTolerance
  /// \brief One sentence: the criterion, and whether a tie occurred and how it was broken.
  std::string Describe() const;
};
/// \brief kCriterionTieTolerance as text ("0.0001").
std::string TieToleranceText();

/// \brief The Table 1 choice of one parameter from its validation AUCs. The AUCs are compared
/// rounded to kCriterionTieTolerance (TiedForBest); among tied values the paper's wins when it is
/// one of them (a tie is no evidence against the paper), else the first in the swept order.
struct SweepChoice {
  int index = -1;            // the chosen value (-1: no value with a defined AUC)
  std::vector<size_t> tied;  // every value tied for the best (one: no tie)
  bool paper_among_tied = false;
};
SweepChoice ChooseSweepValue(const std::vector<double>& aucs, const std::vector<std::string>& values,
                             const std::string& paper_value);

/// \brief C and γ from a subject-grouped grid search on `train`, cached by `cache_key`. Ties within
/// kCriterionTieTolerance go to the smallest C, then the smallest γ (classify/training.h).
SvmOptions ChooseHyperParameters(const ExperimentSetup& setup, const DescriptorSet& train,
                                 const std::string& cache_key, GridChoice* choice = nullptr);

/// \brief C and γ of every experiment: one subject-grouped search on the fit part (validation subjects
/// held out) of the training set's CPC descriptors at the configured [descriptor] (the paper's), cached.
SvmOptions DefaultHyperParameters(const ExperimentSetup& setup, GridChoice* choice = nullptr);

/// \brief Scores of every (candidate, view) of `test` under a model trained on `train` with `svm`
/// (grid search off: C and γ as given), the model cached by `cache_key`.
std::vector<CandidateScore> TrainAndScore(const ExperimentSetup& setup, const DescriptorSet& train,
                                          const DescriptorSet& test, SvmOptions svm,
                                          const std::string& cache_key);

/// \brief Metrics of labelled scores (label 0/1; remnants left out) at the threshold, with intervals.
MetricsRow Summarise(const ExperimentSetup& setup, const std::vector<CandidateScore>& scores,
                     const std::string& method, const std::string& split, const std::string& setting);
LabelledRoc Roc(const std::vector<CandidateScore>& scores, const std::string& method,
                const std::string& split, const std::string& setting);

/// \brief `--shard K/N` on an experiment splits its sweep points: each point is computed (descriptors
/// and models into the caches) by one shard, and a final run without --shard reads them back and writes
/// the results. Owns() says whether this process computes the next point, in sweep order.
class SweepShard {
 public:
  explicit SweepShard(const ExperimentContext& context) : shard_(context.shard) {}
  bool Owns() { return shard_.Owns(next_++); }

 private:
  Shard shard_;
  size_t next_ = 0;
};

/// \brief Writes run.ini (the effective [run], [experiment], [descriptor], [svm], [eval] options and
/// the config as given) and commit.txt into context.out_dir: what every experiment's results carry.
void WriteProvenance(const ExperimentContext& context, const ExperimentSetup& setup);

/// \brief Writes metrics.csv, roc.csv (when curves are given), table.md, WriteProvenance's files and,
/// when plotting is on and curves exist, roc.png (scripts/plot_roc.py) into context.out_dir. A shard
/// run (--shard K/N with N > 1) writes nothing: it has filled the caches for its sweep points.
void WriteResults(const ExperimentContext& context, const ExperimentSetup& setup,
                  const std::vector<MetricsRow>& rows, const std::vector<LabelledRoc>& curves,
                  const std::string& table_markdown, const std::string& roc_title);

/// \brief A markdown table of rows' fixed columns (method, split, setting, P, R, F, AUC); breakdown
/// rows (a `breakdown` column, experiments/breakdowns.h) are left out.
std::string MetricsMarkdown(const std::vector<MetricsRow>& rows);
/// \brief Formats a value with 3 decimals (NaN as "n/a").
std::string Fixed3(double value);

}  // namespace cylhon
