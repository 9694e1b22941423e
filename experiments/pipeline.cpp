#include "experiments/pipeline.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "classify/svm_model.h"
#include "classify/training.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/text.h"
#include "core/version.h"
#include "descriptor/describe.h"
#include "eval/metrics.h"
#include "experiments/cache_entry.h"

#ifndef CYLHON_SOURCE_DIR
#define CYLHON_SOURCE_DIR "."
#endif

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// Identifies a file's version: its path, size and modification time.
std::string FileIdentity(const std::string& path) {
  struct stat status {};
  if (stat(path.c_str(), &status) != 0) throw Error(path + ": cannot read");
  return path + "|" + std::to_string(status.st_size) + "|" + std::to_string(status.st_mtime);
}

const CandidateSet& LoadCandidatesOnce(const std::string& path) {
  static std::map<std::string, CandidateSet> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it == cache.end()) {
    spdlog::info("reading {}", path);
    it = cache.emplace(path, ReadCandidates(path)).first;
  }
  return it->second;
}

DescriptorSet FilterRows(const DescriptorSet& set, const std::function<bool(size_t)>& keep) {
  DescriptorSet out;
  out.dimension = set.dimension;
  out.attributes = set.attributes;
  for (size_t row = 0; row < set.rows(); ++row) {
    if (!keep(row)) continue;
    out.descriptors.insert(out.descriptors.end(), set.Row(row), set.Row(row) + set.dimension);
    out.label.push_back(set.label[row]);
    out.subject.push_back(set.subject[row]);
    out.view.push_back(set.view[row]);
    out.hypothesis_deg.push_back(set.hypothesis_deg[row]);
    out.true_front.push_back(set.true_front[row]);
    out.frontal_deg.push_back(set.frontal_deg[row]);
    out.sample_id.push_back(set.sample_id[row]);
    out.candidate.push_back(set.candidate[row]);
  }
  return out;
}

std::string SvmKey(const SvmOptions& svm) { return SvmOptionsBinding().Format(svm); }

}  // namespace

ExperimentSetup ExperimentSetup::From(const ExperimentContext& context) {
  ExperimentSetup setup;
  setup.experiment = ExperimentOptionsBinding().Parse(context.config);
  setup.descriptor = DescriptorOptionsBinding().Parse(context.config);
  setup.svm = SvmOptionsBinding().Parse(context.config);
  setup.eval = EvalOptionsBinding().Parse(context.config);
  setup.seed = static_cast<uint64_t>(context.run.seed);
  setup.threads = context.run.threads;
  return setup;
}

std::string CandidatesPath(const ExperimentOptions& options, const std::string& dataset) {
  const std::string path = options.work_dir + "/candidates/" + dataset + ".h5";
  if (!fs::exists(path)) {
    throw Error(path + ": candidates of dataset '" + dataset +
                "' are missing (make them with scripts/reproduce.sh, or set [experiment] work_dir)");
  }
  return path;
}

DescriptorSet CachedDescriptors(const ExperimentSetup& setup, const std::string& dataset,
                                const DescriptorOptions& options) {
  const std::string candidates_path = CandidatesPath(setup.experiment, dataset);
  const std::string key = DescriptorOptionsBinding().Format(options) + FileIdentity(candidates_path);
  const std::string path =
      setup.experiment.work_dir + "/descriptors/" + dataset + "-" + Hex64(StableHash(key)) + ".h5";
  if (UsableCachedStore(path, key)) return ReadDescriptors(path);
  DescribeStats stats;
  DescriptorSet set =
      DescribeCandidates(LoadCandidatesOnce(candidates_path), options, {}, &stats, candidates_path);
  spdlog::info("describe {}: {}", dataset, stats.Summary());
  set.attributes["candidates"] = candidates_path;
  set.attributes["cache_key"] = CacheKeyAttribute(key);
  WriteDescriptors(path, set);
  return set;
}

DescriptorSet SubjectSplit(const DescriptorSet& set, double validation_fraction, uint64_t seed,
                           bool validation) {
  const uint64_t bound = static_cast<uint64_t>(validation_fraction * 1000000.0);
  return FilterRows(set, [&](size_t row) {
    const bool held_out = StableHash(set.subject[row], seed ^ 0x5A17ULL) % 1000000 < bound;
    return held_out == validation;
  });
}

DescriptorSet SelectViews(const DescriptorSet& set, bool single) {
  return FilterRows(set, [&](size_t row) { return single ? set.view[row] >= 1 : set.view[row] == -1; });
}

std::string GridChoice::Describe() const {
  if (!searched) return "C and γ as configured (grid search off)";
  char criterion_text[32];
  std::snprintf(criterion_text, sizeof(criterion_text), "%.4f", criterion);
  std::string text = std::string("cross-validated criterion ") + criterion_text;
  if (tied <= 1) return text + " (no tie)";
  return text + "; " + std::to_string(tied) + " grid points tied within " + TieToleranceText() +
         ", broken by the smallest C, then the smallest γ";
}

std::string TieToleranceText() {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", kCriterionTieTolerance);
  return text;
}

SweepChoice ChooseSweepValue(const std::vector<double>& aucs, const std::vector<std::string>& values,
                             const std::string& paper_value) {
  CYLHON_CHECK(aucs.size() == values.size());
  SweepChoice choice;
  choice.tied = TiedForBest(aucs);
  if (choice.tied.empty()) return choice;
  choice.index = static_cast<int>(choice.tied.front());
  for (size_t i : choice.tied) {
    if (values[i] != paper_value) continue;
    choice.index = static_cast<int>(i);
    choice.paper_among_tied = true;
  }
  return choice;
}

SvmOptions ChooseHyperParameters(const ExperimentSetup& setup, const DescriptorSet& train,
                                 const std::string& cache_key, GridChoice* choice) {
  SvmOptions svm = setup.svm;
  if (choice != nullptr) *choice = GridChoice{};
  if (!svm.grid_search) return svm;
  // "ties=" names the tie rule: a choice cached before it (broken by float noise) is not reused.
  const std::string key = cache_key + SvmKey(svm) + "ties=" + TieToleranceText() + ",smallest C,smallest gamma";
  const std::string path =
      setup.experiment.work_dir + "/models/" + Hex64(StableHash(key, setup.seed)) + ".grid";
  if (UsableCachedFile(path, key)) {
    std::ifstream file(path);
    GridChoice cached;
    cached.searched = true;
    if (file >> svm.c >> svm.gamma >> cached.criterion >> cached.tied) {
      svm.grid_search = false;
      if (choice != nullptr) *choice = cached;
      return svm;
    }
    svm = setup.svm;
  }
  spdlog::info("grid search over C x gamma ({}-fold, subject-grouped) on {} rows", svm.folds, train.rows());
  const GridSearchResult result =
      GridSearch(train, TrainingRows(train), svm, setup.seed, setup.threads);
  spdlog::info("chosen C = {} gamma = {} (cross-validated criterion {:.4f}, {} point(s) tied within {})",
               result.c, result.gamma, result.criterion, result.tied, TieToleranceText());
  std::ostringstream text;
  text.precision(17);
  text << result.c << " " << result.gamma << " " << result.criterion << " " << result.tied << "\n";
  CachedFileOutput entry(path, key);
  entry.Write(
      [&](const std::string& temp_path) { WriteTextFileAtomically(temp_path, text.str()); });
  entry.Commit();
  svm.c = result.c;
  svm.gamma = result.gamma;
  svm.grid_search = false;
  if (choice != nullptr) *choice = {true, result.criterion, result.tied};
  return svm;
}

SvmOptions DefaultHyperParameters(const ExperimentSetup& setup, GridChoice* choice) {
  const DescriptorSet train =
      SelectViews(CachedDescriptors(setup, setup.experiment.train_dataset, setup.descriptor), false);
  return ChooseHyperParameters(
      setup, SubjectSplit(train, setup.experiment.validation_fraction, setup.seed, false),
      "defaults-fit|" + DescriptorOptionsBinding().Format(setup.descriptor), choice);
}

std::vector<CandidateScore> TrainAndScore(const ExperimentSetup& setup, const DescriptorSet& train,
                                          const DescriptorSet& test, SvmOptions svm,
                                          const std::string& cache_key) {
  svm.grid_search = false;
  const std::string key = cache_key + SvmKey(svm);
  const std::string path =
      setup.experiment.work_dir + "/models/" + Hex64(StableHash(key, setup.seed)) + ".svm";
  SvmModel model;
  if (UsableCachedFile(path, key)) {
    model = SvmModel::Load(path);
  } else {
    model = SvmModel::Train(train, TrainingRows(train), SvmTrainParams::From(svm), setup.seed);
    CachedFileOutput entry(path, key);
    entry.Write([&](const std::string& temp_path) { model.Save(temp_path); });
    entry.Commit();
  }
  return ScoreCandidates(test, ScoreRows(model, test, setup.threads));
}

MetricsRow Summarise(const ExperimentSetup& setup, const std::vector<CandidateScore>& scores,
                     const std::string& method, const std::string& split, const std::string& setting) {
  std::vector<double> values;
  std::vector<bool> is_human;
  for (const auto& score : scores) {
    if (score.label != 0 && score.label != 1) continue;
    values.push_back(score.score);
    is_human.push_back(score.label == 1);
  }
  const ClassificationSummary summary = SummariseClassification(
      values, is_human, setup.eval.threshold, setup.eval.bootstrap_replicates,
      SeedFor(setup.seed, method + split + setting), setup.eval.interval_level);
  MetricsRow row = MakeMetricsRow(method, split, setting, summary);
  row.Add("humans", static_cast<double>(std::count(is_human.begin(), is_human.end(), true)));
  row.Add("objects", static_cast<double>(std::count(is_human.begin(), is_human.end(), false)));
  return row;
}

LabelledRoc Roc(const std::vector<CandidateScore>& scores, const std::string& method,
                const std::string& split, const std::string& setting) {
  std::vector<double> values;
  std::vector<bool> is_human;
  for (const auto& score : scores) {
    if (score.label != 0 && score.label != 1) continue;
    values.push_back(score.score);
    is_human.push_back(score.label == 1);
  }
  return {method, split, setting, RocCurve(values, is_human)};
}

std::string Fixed3(double value) {
  if (std::isnan(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}

std::string MetricsMarkdown(const std::vector<MetricsRow>& rows) {
  std::string text = "| method | split | setting | precision | recall | F | AUC |\n|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const bool breakdown = std::any_of(row.extra.begin(), row.extra.end(),
                                       [](const auto& column) { return column.first == "breakdown"; });
    if (breakdown) continue;  // BreakdownMarkdown shows those
    text += "| " + row.method + " | " + row.split + " | " + row.setting + " | " + Fixed3(row.precision) +
            " | " + Fixed3(row.recall) + " | " + Fixed3(row.f1) + " | " + Fixed3(row.auc) + " |\n";
  }
  return text;
}

void WriteProvenance(const ExperimentContext& context, const ExperimentSetup& setup) {
  const std::string dir = context.out_dir;
  std::string run_ini = "# what produced these results: cylhon experiment " + context.name + "\n" +
                        "# effective options\n[run]\nseed = " + std::to_string(context.run.seed) +
                        "\n[experiment]\n" + ExperimentOptionsBinding().Format(setup.experiment) +
                        "[descriptor]\n" + DescriptorOptionsBinding().Format(setup.descriptor) +
                        "[svm]\n" + SvmOptionsBinding().Format(setup.svm) +
                        "[eval]\n" + EvalOptionsBinding().Format(setup.eval) +
                        "# the config as given (files + --set)\n";
  std::istringstream given(context.config_text);
  for (std::string line; std::getline(given, line);) run_ini += "#   " + line + "\n";
  WriteTextFileAtomically(dir + "/run.ini", run_ini);
  WriteTextFileAtomically(dir + "/commit.txt", std::string("cylhon ") + Version() + " commit " + GitCommit() + "\n");
}

void WriteResults(const ExperimentContext& context, const ExperimentSetup& setup,
                  const std::vector<MetricsRow>& rows, const std::vector<LabelledRoc>& curves,
                  const std::string& table_markdown, const std::string& roc_title) {
  if (!context.shard.IsWhole()) {
    spdlog::info("{} shard {}: its sweep points are in the caches; run without --shard to write {}",
                 context.name, context.shard.ToString(), context.out_dir);
    return;
  }
  const std::string dir = context.out_dir;
  WriteMetricsCsv(dir + "/metrics.csv", rows);
  WriteProvenance(context, setup);
  WriteTextFileAtomically(dir + "/table.md", table_markdown);
  if (curves.empty()) return;
  WriteRocCsv(dir + "/roc.csv", curves);
  if (!setup.experiment.plot) return;
  const std::string script = std::string(CYLHON_SOURCE_DIR) + "/scripts/plot_roc.py";
  // matplotlib picks the format from the name, so the temporary one keeps ".png"; renamed when
  // whole.
  const std::string temp_png = dir + "/roc.tmp." + std::to_string(::getpid()) + ".png";
  const std::string command = "/usr/bin/python3 '" + script + "' '" + dir + "/roc.csv' '" +
                              temp_png + "' '" + roc_title + "'";
  if (std::system(command.c_str()) != 0) {
    std::remove(temp_png.c_str());
    throw Error(dir + "/roc.png: plotting failed: " + WriteFailureCause(dir + "/roc.png", 0) +
                " (" + command + ")");
  }
  std::error_code error;
  fs::rename(temp_png, dir + "/roc.png", error);
  if (error)
    throw Error(dir + "/roc.png: cannot move the finished plot into place: " + error.message());
}

}  // namespace cylhon
