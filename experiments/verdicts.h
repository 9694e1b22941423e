// Does the paper's ordering hold here? For each ordering the paper claims (Fig. 9 best
// radius, Fig. 10 best polyhedron, Fig. 11 CPC > Max-SPC > SPC, Table 2 ours vs HOG), the paired
// bootstrap interval of the AUC and of the F difference (the claimed-better method minus the
// other) on the same items, and its verdict: "holds", "reversed" or "not resolved at this size"
// (eval/paired_bootstrap.h). Replicates, level and seed come from [eval] and [run] seed, so the
// same config and seed give the same bytes. Written to verdicts.csv beside metrics.csv.
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.h"
#include "experiments/pipeline.h"

namespace cylhon {

/// \brief One method's scores in a comparison, with the threshold its F is taken at.
struct ComparedMethod {
  std::string name;  // "cylhon radius_m=0.5", "HOG-CC", ...
  const std::vector<CandidateScore>* scores = nullptr;
  double threshold = 0.5;
};

/// \brief One claim, one statistic.
struct ClaimVerdict {
  std::string claim;  // "R = 0.5 m best", "CPC > Max-SPC", ...
  std::string split;
  std::string better;     // the method the paper says is better (a)
  std::string worse;      // b
  std::string statistic;  // "auc" or "f1"
  Interval difference;    // statistic(a) − statistic(b), paired bootstrap interval
  std::string verdict;    // Verdict(difference)
  std::string pairing;    // "candidate" or "cluster"
  int64_t items = 0;      // paired items (candidates, or clusters) in the comparison
  int64_t humans = 0;     // of them, people
  int64_t unpaired = 0;   // labelled items of either method without a partner (left out)
};

/// \brief Both statistics of `better` − `worse` on the labelled candidates both scored, joined by
/// candidate index (in candidates.h5; each method scores a candidate once — a CPC, or a Kinect /
/// any-Kinect score of the same CPC candidate): PairedBootstrapDifference.
std::vector<ClaimVerdict> CompareOnSameCandidates(const ExperimentSetup& setup,
                                                  const std::string& claim,
                                                  const std::string& split,
                                                  const ComparedMethod& better,
                                                  const ComparedMethod& worse);

/// \brief Both statistics when the two methods score different items of the same clusters (a
/// person or object of a frame, joined by (sample_id, subject) as MaxOverViews joins Kinect parts):
/// CPC and Max-SPC one score per cluster, SPC one per Kinect view of it. The paired cluster
/// bootstrap draws clusters and each method keeps all its items of them, so each statistic is the
/// one its metrics row reports (SPC pooled over views). Clusters only one method scored are left
/// out.
std::vector<ClaimVerdict> CompareOnSameClusters(const ExperimentSetup& setup,
                                                const std::string& claim, const std::string& split,
                                                const ComparedMethod& better,
                                                const ComparedMethod& worse);

/// \brief verdicts.csv: claim,split,better,worse,statistic,difference,low,high,verdict,pairing,
/// items,humans,unpaired,replicates,level.
std::string VerdictsCsv(const std::vector<ClaimVerdict>& verdicts, const ExperimentSetup& setup);
/// \brief Writes verdicts.csv into context.out_dir (nothing for a --shard run or no verdicts).
void WriteVerdicts(const ExperimentContext& context, const ExperimentSetup& setup,
                   const std::vector<ClaimVerdict>& verdicts);

/// \brief The table.md section: one line per claim and split with the AUC and F verdicts and
/// intervals, then how the items were paired.
std::string VerdictsMarkdown(const std::vector<ClaimVerdict>& verdicts,
                             const ExperimentSetup& setup);

}  // namespace cylhon
