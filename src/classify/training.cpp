#include "classify/training.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

#include "classify/platt.h"
#include "classify/subject_folds.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// Model-selection criteria, kept here so cylhon_classify does not depend on cylhon_eval (the
// reported metrics come from src/eval/metrics.h).

// Mann-Whitney AUC with ties counted one half, from average ranks.
double RankAuc(const std::vector<double>& values, const std::vector<int>& is_human) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  double human_rank_sum = 0.0;
  double humans = 0.0;
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin;
    while (end < order.size() && values[order[end]] == values[order[begin]]) ++end;
    const double average_rank = 0.5 * static_cast<double>(begin + 1 + end);  // ranks begin+1..end
    for (size_t i = begin; i < end; ++i) {
      if (is_human[order[i]]) {
        human_rank_sum += average_rank;
        humans += 1.0;
      }
    }
    begin = end;
  }
  const double objects = static_cast<double>(values.size()) - humans;
  if (humans == 0.0 || objects == 0.0) return NAN;
  return (human_rank_sum - humans * (humans + 1.0) / 2.0) / (humans * objects);
}

// F1 of predicting human for a decision value > 0.
double DecisionF1(const std::vector<double>& values, const std::vector<int>& is_human) {
  double true_positives = 0.0, false_positives = 0.0, false_negatives = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    const bool predicted = values[i] > 0.0;
    if (predicted && is_human[i]) true_positives += 1.0;
    if (predicted && !is_human[i]) false_positives += 1.0;
    if (!predicted && is_human[i]) false_negatives += 1.0;
  }
  const double denominator = 2.0 * true_positives + false_positives + false_negatives;
  return denominator == 0.0 ? 0.0 : 2.0 * true_positives / denominator;
}

// Each row's subject (its group for SubjectGroupedFolds) and class (1 human, 0 object).
void SubjectsAndClasses(const DescriptorSet& set, const std::vector<size_t>& rows,
                        std::vector<std::string>* groups, std::vector<int>* is_human) {
  for (size_t row : rows) {
    groups->push_back(set.subject[row]);
    is_human->push_back(set.label[row] == 1 ? 1 : 0);
  }
}

// The number of folds a SubjectGroupedFolds result uses.
int FoldCount(const std::vector<int>& fold_of) {
  return *std::max_element(fold_of.begin(), fold_of.end()) + 1;
}

// Throws naming `key` when leaving out some fold leaves one class only to train on.
void CheckEachFoldLeavesBothClasses(const std::vector<int>& fold_of,
                                    const std::vector<int>& is_human, const std::string& key) {
  const int folds = FoldCount(fold_of);
  for (int fold = 0; fold < folds; ++fold) {
    int humans_outside = 0, objects_outside = 0;
    for (size_t i = 0; i < fold_of.size(); ++i) {
      if (fold_of[i] != fold) (is_human[i] ? humans_outside : objects_outside)++;
    }
    if (humans_outside == 0 || objects_outside == 0) {
      throw Error(key + ": leaving out fold " + std::to_string(fold + 1) +
                  " leaves one class only (expected at least 2 human and 2 object subjects)");
    }
  }
}

// The decision value of every rows[i] from the model trained on the other folds (fold_of[i] is its
// fold), each fold's model trained with `params` (no probability model), `threads` folds at once.
std::vector<double> HeldOutDecisionValues(const DescriptorSet& set, const std::vector<size_t>& rows,
                                          const std::vector<int>& fold_of,
                                          const SvmTrainParams& params, uint64_t seed,
                                          int threads = 1) {
  const int folds = FoldCount(fold_of);
  std::vector<double> values(rows.size(), 0.0);
  auto run_fold = [&](int fold) {
    std::vector<size_t> train_rows, test_items;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (fold_of[i] == fold) {
        test_items.push_back(i);
      } else {
        train_rows.push_back(rows[i]);
      }
    }
    const SvmModel model = SvmModel::Train(set, train_rows, params, seed);
    for (size_t i : test_items) values[i] = model.DecisionValue(set.Row(rows[i]), set.dimension);
  };
  ParallelFor(static_cast<size_t>(folds), threads,
              [&](size_t fold) { run_fold(static_cast<int>(fold)); });
  return values;
}

}  // namespace

std::vector<size_t> TrainingRows(const DescriptorSet& set) {
  std::vector<size_t> rows;
  for (size_t row = 0; row < set.rows(); ++row) {
    const bool human_front = set.label[row] == 1 && set.true_front[row] == 1;
    const bool object_hypothesis = set.label[row] == 0 && set.true_front[row] == 0;
    if (human_front || object_hypothesis) rows.push_back(row);
  }
  return rows;
}

std::vector<size_t> TiedForBest(const std::vector<double>& values, double tolerance) {
  CYLHON_CHECK(tolerance > 0.0);
  std::vector<size_t> tied;
  long long best = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) continue;
    const long long rounded = std::llround(values[i] / tolerance);
    if (tied.empty() || rounded > best) {
      tied.assign(1, i);
      best = rounded;
    } else if (rounded == best) {
      tied.push_back(i);
    }
  }
  return tied;
}

GridSearchResult GridSearch(const DescriptorSet& set, const std::vector<size_t>& rows,
                            const SvmOptions& options, uint64_t seed, int threads) {
  std::vector<std::string> groups;
  std::vector<int> is_human;
  SubjectsAndClasses(set, rows, &groups, &is_human);
  const int subjects = CountGroups(groups);
  if (subjects < 2) {
    throw Error("[svm] grid_search: the training data holds " + std::to_string(subjects) +
                " subject(s) (expected at least 2 for subject-grouped cross-validation)");
  }
  const std::vector<int> fold_of = SubjectGroupedFolds(groups, is_human, options.folds, seed);
  const int folds = FoldCount(fold_of);
  CheckEachFoldLeavesBothClasses(fold_of, is_human, "[svm] folds");

  GridSearchResult result;
  result.folds = folds;
  const std::vector<double> c_values = ParseGrid(options.c_grid, "[svm] c_grid");
  const std::vector<double> gamma_values = options.kernel == SvmKernel::kRbf
                                               ? ParseGrid(options.gamma_grid, "[svm] gamma_grid")
                                               : std::vector<double>{0.0};
  for (double c : c_values) {
    for (double gamma : gamma_values) result.points.push_back({c, gamma, 0.0});
  }

  // Each point: train on k-1 folds, decision values on the held-out fold, pooled over all folds.
  auto evaluate = [&](GridPoint* point) {
    SvmTrainParams params = SvmTrainParams::From(options);
    params.c = point->c;
    params.gamma = point->gamma;
    params.probability = false;
    const std::vector<double> held_out_values =
        HeldOutDecisionValues(set, rows, fold_of, params, seed);
    point->criterion = options.criterion == GridCriterion::kAuc
                           ? RankAuc(held_out_values, is_human)
                           : DecisionF1(held_out_values, is_human);
    if (point->gamma <= 0.0) point->gamma = 1.0 / std::max(1, set.dimension);
  };

  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < result.points.size(); i = next++) evaluate(&result.points[i]);
  };
  const int worker_count =
      std::max(1, std::min<int>(threads, static_cast<int>(result.points.size())));
  std::vector<std::thread> workers;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  for (int t = 1; t < worker_count; ++t) {
    workers.emplace_back([&] {
      try {
        worker();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = result.points.size();
      }
    });
  }
  try {
    worker();
  } catch (...) {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    next = result.points.size();
  }
  for (std::thread& thread : workers) thread.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<double> criteria;
  for (const GridPoint& point : result.points) criteria.push_back(point.criterion);
  const std::vector<size_t> tied = TiedForBest(criteria);
  if (tied.empty()) {
    throw Error(
        "[svm] grid_search: no grid point gave a defined criterion (does the training data "
        "hold both classes?)");
  }
  // The tie rule (training.h): the smallest C, then the smallest γ.
  size_t chosen = tied.front();
  for (size_t i : tied) {
    const GridPoint& point = result.points[i];
    const GridPoint& best = result.points[chosen];
    if (point.c < best.c || (point.c == best.c && point.gamma < best.gamma)) chosen = i;
  }
  result.c = result.points[chosen].c;
  result.gamma = result.points[chosen].gamma;
  result.criterion = result.points[chosen].criterion;
  result.tied = static_cast<int>(tied.size());
  return result;
}

SvmModel TrainClassifier(const DescriptorSet& set, const SvmOptions& options, uint64_t seed,
                         int threads, TrainSummary* summary) {
  const std::vector<size_t> rows = TrainingRows(set);
  TrainSummary local;
  for (size_t row : rows) (set.label[row] == 1 ? local.human_rows : local.object_rows)++;
  std::vector<std::string> groups;
  std::vector<int> is_human;
  SubjectsAndClasses(set, rows, &groups, &is_human);
  local.subjects = CountGroups(groups);
  if (local.human_rows == 0 || local.object_rows == 0) {
    throw Error(
        "descriptors: " + std::to_string(local.human_rows) + " human true-front rows and " +
        std::to_string(local.object_rows) +
        " object rows to train on (expected both; were the descriptors made with true-front "
        "rows?)");
  }
  SvmTrainParams params = SvmTrainParams::From(options);
  if (options.grid_search) {
    local.grid = GridSearch(set, rows, options, seed, threads);
    local.searched = true;
    params.c = local.grid.c;
    params.gamma = local.grid.gamma;
  }
  local.c = params.c;
  local.gamma = params.gamma > 0.0 ? params.gamma : 1.0 / std::max(1, set.dimension);
  // Platt's sigmoid on held-out decision values: each row scored by a model that never saw its
  // subject (the final model's C and γ, fewer rows). The folds are checked before any training.
  const bool own_platt = options.probability && options.probability_folds >= 2;
  std::vector<int> platt_fold_of;
  if (own_platt) {
    if (local.subjects < 2) {
      throw Error("[svm] probability_folds: the training data holds " +
                  std::to_string(local.subjects) +
                  " subject(s) (expected at least 2 for subject-grouped folds)");
    }
    platt_fold_of = SubjectGroupedFolds(groups, is_human, options.probability_folds, seed);
    CheckEachFoldLeavesBothClasses(platt_fold_of, is_human, "[svm] probability_folds");
    params.probability = false;
  }
  SvmModel model = SvmModel::Train(set, rows, params, seed);
  if (own_platt) {
    local.probability_folds = FoldCount(platt_fold_of);
    local.platt = FitPlattSigmoid(
        HeldOutDecisionValues(set, rows, platt_fold_of, params, seed, threads), is_human);
    model.SetProbabilityModel(local.platt);
  }
  if (summary != nullptr) *summary = local;
  return model;
}

}  // namespace cylhon
