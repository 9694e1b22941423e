// From per-row probabilities to per-candidate scores (paper §2.3, DESIGN §5): a candidate's score
// is the best probability over its N orientation hypotheses, and the argmax is its orientation
// estimate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "classify/svm_model.h"
#include "io/stores.h"

namespace cylhon {

/// \brief The classification of one (candidate, view).
struct CandidateScore {
  int64_t candidate = -1;           // index in candidates.h5
  int view = -1;                    // -1 CPC, i single Kinect i
  std::string sample_id;            // "session/frame"
  std::string subject;              // subject or asset id, "" for none
  int label = -1;                   // 1 human, 0 object, -1 remnant
  float frontal_deg = NAN;          // ground-truth front (NaN for objects)
  double score = 0.0;               // max over hypotheses of P(human)
  float best_hypothesis_deg = NAN;  // the hypothesis reaching it: the orientation estimate
  int hypotheses = 0;               // N, hypothesis rows seen
};

/// \brief The model's score (SvmModel::Scores, 64 consecutive rows a batch) of every row with
/// true_front == 0; NaN on true-front rows (they only train). Runs `threads` batches at once; the
/// result does not depend on it.
std::vector<double> ScoreRows(const SvmModel& model, const DescriptorSet& set, int threads = 1);

/// \brief Groups hypothesis rows (true_front == 0) by (candidate, view), in order of first
/// appearance, keeping the best score and its hypothesis (the first among equal scores).
/// \param[in] row_scores  one score per row of `set` (NaN rows are skipped)
std::vector<CandidateScore> ScoreCandidates(const DescriptorSet& set,
                                            const std::vector<double>& row_scores);

/// \brief Max-SPC (paper §3.2): per cluster, the best score over its single views (view >= 1), with
/// view set to 0. CPC scores (view -1) are ignored. In candidates.h5 each Kinect's part of a cluster
/// is a candidate of its own; the parts of a labelled cluster are joined by (sample_id, subject)
/// (label matching gives a frame's subject to one cluster), an unlabelled part stays alone.
std::vector<CandidateScore> MaxOverViews(const std::vector<CandidateScore>& scores);

}  // namespace cylhon
