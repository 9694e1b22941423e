#include "experiments/verdicts.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"
#include "eval/paired_bootstrap.h"

namespace cylhon {
namespace {

std::string Signed3(double value) {
  if (std::isnan(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%+.3f", value);
  return buffer;
}

// Shortest text that reads back to the same double (as metrics.csv writes numbers).
std::string Number(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

uint64_t VerdictSeed(const ExperimentSetup& setup, const std::string& claim,
                     const std::string& split, const ComparedMethod& better,
                     const ComparedMethod& worse) {
  // One seed for both statistics: the AUC and F intervals come from the same resamples.
  return SeedFor(setup.seed,
                 "verdict|" + claim + "|" + split + "|" + better.name + "|" + worse.name);
}

// F at each method's own threshold: scores shifted by it and thresholded at 0 (x - t >= 0 exactly
// when x >= t for finite doubles), so one statistic serves both methods.
Statistic FAtZero() {
  return [](const std::vector<double>& scores, const std::vector<bool>& is_human) {
    return ConfusionAt(scores, is_human, 0.0).F1();
  };
}

std::vector<double> Shifted(const std::vector<double>& scores, double threshold) {
  std::vector<double> out(scores);
  for (double& value : out) value -= threshold;
  return out;
}

ClaimVerdict Make(const std::string& claim, const std::string& split, const ComparedMethod& better,
                  const ComparedMethod& worse, const std::string& statistic,
                  const Interval& difference, const std::string& pairing) {
  ClaimVerdict verdict;
  verdict.claim = claim;
  verdict.split = split;
  verdict.better = better.name;
  verdict.worse = worse.name;
  verdict.statistic = statistic;
  verdict.difference = difference;
  verdict.verdict = Verdict(difference);
  verdict.pairing = pairing;
  return verdict;
}

bool Labelled(const CandidateScore& score) { return score.label == 0 || score.label == 1; }

}  // namespace

std::vector<ClaimVerdict> CompareOnSameCandidates(const ExperimentSetup& setup,
                                                  const std::string& claim,
                                                  const std::string& split,
                                                  const ComparedMethod& better,
                                                  const ComparedMethod& worse) {
  CYLHON_CHECK(better.scores != nullptr && worse.scores != nullptr);
  std::map<int64_t, const CandidateScore*> partner;
  int64_t worse_labelled = 0;
  for (const CandidateScore& score : *worse.scores) {
    if (!Labelled(score)) continue;
    ++worse_labelled;
    if (!partner.emplace(score.candidate, &score).second)
      throw Error("verdict " + claim + ": " + worse.name + " scores candidate " +
                  std::to_string(score.candidate) + " twice (expected one score per candidate)");
  }
  std::vector<double> a, b;
  std::vector<bool> is_human;
  int64_t better_labelled = 0;
  for (const CandidateScore& score : *better.scores) {
    if (!Labelled(score)) continue;
    ++better_labelled;
    const auto found = partner.find(score.candidate);
    if (found == partner.end() || found->second->label != score.label) continue;
    a.push_back(score.score);
    b.push_back(found->second->score);
    is_human.push_back(score.label == 1);
  }
  const int replicates = setup.eval.bootstrap_replicates;
  const double level = setup.eval.interval_level;
  const uint64_t seed = VerdictSeed(setup, claim, split, better, worse);
  const Interval auc = PairedBootstrapDifference(a, b, is_human, Auc, replicates, seed, level);
  const Interval f1 =
      PairedBootstrapDifference(Shifted(a, better.threshold), Shifted(b, worse.threshold), is_human,
                                FAtZero(), replicates, seed, level);
  std::vector<ClaimVerdict> verdicts = {Make(claim, split, better, worse, "auc", auc, "candidate"),
                                        Make(claim, split, better, worse, "f1", f1, "candidate")};
  for (ClaimVerdict& verdict : verdicts) {
    verdict.items = static_cast<int64_t>(a.size());
    verdict.humans = std::count(is_human.begin(), is_human.end(), true);
    verdict.unpaired = better_labelled + worse_labelled - 2 * verdict.items;
  }
  return verdicts;
}

std::vector<ClaimVerdict> CompareOnSameClusters(const ExperimentSetup& setup,
                                                const std::string& claim, const std::string& split,
                                                const ComparedMethod& better,
                                                const ComparedMethod& worse) {
  CYLHON_CHECK(better.scores != nullptr && worse.scores != nullptr);
  using Key = std::pair<std::string, std::string>;  // (sample_id, subject): a labelled cluster
  std::map<Key, int> worse_label;
  for (const CandidateScore& score : *worse.scores)
    if (Labelled(score) && !score.subject.empty())
      worse_label[{score.sample_id, score.subject}] = score.label;
  // Clusters both methods scored, numbered in the order `better` first scores them.
  std::map<Key, size_t> cluster_of;
  std::vector<int> cluster_label;
  for (const CandidateScore& score : *better.scores) {
    if (!Labelled(score) || score.subject.empty()) continue;
    const Key key{score.sample_id, score.subject};
    const auto found = worse_label.find(key);
    if (found == worse_label.end() || found->second != score.label) continue;
    if (cluster_of.emplace(key, cluster_label.size()).second) cluster_label.push_back(score.label);
  }
  // A method's items of the paired clusters (F: shifted by its threshold); `left_out` counts the
  // rest.
  auto collect = [&](const ComparedMethod& method, bool shift, int64_t* left_out) {
    ClusteredScores out;
    for (const CandidateScore& score : *method.scores) {
      if (!Labelled(score)) continue;
      const auto found = cluster_of.find({score.sample_id, score.subject});
      if (score.subject.empty() || found == cluster_of.end()) {
        if (left_out != nullptr) ++*left_out;
        continue;
      }
      out.scores.push_back(shift ? score.score - method.threshold : score.score);
      out.is_human.push_back(score.label == 1);
      out.cluster.push_back(found->second);
    }
    return out;
  };
  const int replicates = setup.eval.bootstrap_replicates;
  const double level = setup.eval.interval_level;
  const uint64_t seed = VerdictSeed(setup, claim, split, better, worse);
  const size_t clusters = cluster_label.size();
  int64_t unpaired = 0;
  const ClusteredScores a = collect(better, false, &unpaired), b = collect(worse, false, &unpaired);
  const Interval auc =
      PairedClusterBootstrapDifference(a, b, clusters, Auc, replicates, seed, level);
  const ClusteredScores a_f = collect(better, true, nullptr), b_f = collect(worse, true, nullptr);
  const Interval f1 =
      PairedClusterBootstrapDifference(a_f, b_f, clusters, FAtZero(), replicates, seed, level);
  std::vector<ClaimVerdict> verdicts = {Make(claim, split, better, worse, "auc", auc, "cluster"),
                                        Make(claim, split, better, worse, "f1", f1, "cluster")};
  for (ClaimVerdict& verdict : verdicts) {
    verdict.items = static_cast<int64_t>(clusters);
    verdict.humans = std::count(cluster_label.begin(), cluster_label.end(), 1);
    verdict.unpaired = unpaired;
  }
  return verdicts;
}

std::string VerdictsCsv(const std::vector<ClaimVerdict>& verdicts, const ExperimentSetup& setup) {
  std::string text =
      "claim,split,better,worse,statistic,difference,low,high,verdict,pairing,items,humans,"
      "unpaired,replicates,level\n";
  auto field = [](const std::string& value) {
    if (value.find_first_of(",\"\n") == std::string::npos) return value;
    std::string quoted = "\"";
    for (char c : value) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  for (const ClaimVerdict& v : verdicts) {
    text += field(v.claim) + "," + field(v.split) + "," + field(v.better) + "," + field(v.worse) +
            "," + v.statistic + "," + Number(v.difference.value) + "," + Number(v.difference.low) +
            "," + Number(v.difference.high) + "," + v.verdict + "," + v.pairing + "," +
            std::to_string(v.items) + "," + std::to_string(v.humans) + "," +
            std::to_string(v.unpaired) + "," + std::to_string(setup.eval.bootstrap_replicates) +
            "," + Number(setup.eval.interval_level) + "\n";
  }
  return text;
}

void WriteVerdicts(const ExperimentContext& context, const ExperimentSetup& setup,
                   const std::vector<ClaimVerdict>& verdicts) {
  if (!context.shard.IsWhole() || verdicts.empty()) return;
  WriteTextFileAtomically(context.out_dir + "/verdicts.csv", VerdictsCsv(verdicts, setup));
}

std::string VerdictsMarkdown(const std::vector<ClaimVerdict>& verdicts,
                             const ExperimentSetup& setup) {
  char level[16];
  std::snprintf(level, sizeof(level), "%g", 100 * setup.eval.interval_level);
  std::string text =
      "## Does the paper's ordering hold? (paired bootstrap, " +
      std::to_string(setup.eval.bootstrap_replicates) + " replicates, " + level +
      " % intervals of the difference, better − worse)\n\n"
      "| claim | split | AUC difference [interval] | verdict | F difference [interval] | verdict | "
      "paired items (people) |\n|---|---|---|---|---|---|---|\n";
  bool clusters = false, candidates = false;
  for (size_t i = 0; i + 1 < verdicts.size(); i += 2) {
    const ClaimVerdict& auc = verdicts[i];
    const ClaimVerdict& f1 = verdicts[i + 1];
    CYLHON_CHECK(auc.statistic == "auc" && f1.statistic == "f1");
    auto cell = [](const ClaimVerdict& v) {
      return Signed3(v.difference.value) + " [" + Signed3(v.difference.low) + ", " +
             Signed3(v.difference.high) + "] | " + v.verdict;
    };
    text += "| " + auc.claim + " | " + auc.split + " | " + cell(auc) + " | " + cell(f1) + " | " +
            std::to_string(auc.items) + " (" + std::to_string(auc.humans) + ")" +
            (auc.unpaired ? ", " + std::to_string(auc.unpaired) + " unpaired left out" : "") +
            " |\n";
    (auc.pairing == "cluster" ? clusters : candidates) = true;
  }
  text +=
      "\n\"holds\": the interval lies above 0; \"reversed\": below 0; otherwise \"not resolved "
      "at this size\". Each replicate resamples the items once for both methods. F is each "
      "method's at its own threshold.";
  if (candidates)
    text +=
        " Candidate pairing: both methods' scores of the same candidate (by its index in "
        "candidates.h5).";
  if (clusters)
    text +=
        " Cluster pairing: the items are the people and objects of each frame (sample, "
        "subject); CPC and Max-SPC score each once, SPC once per Kinect view, and a replicate "
        "draws clusters with all their views, so SPC's statistic is the pooled one of its "
        "metrics row.";
  return text + " Every interval is in verdicts.csv.\n";
}

}  // namespace cylhon
