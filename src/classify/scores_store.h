// scores.h5 (the output of `cylhon evaluate`): one row per (candidate, view) with its score and
// orientation estimate. Written to a temporary name and renamed when complete; readable with h5py.
//
//   /score float64 [K]   best P(human) over the hypotheses      /label int8 [K]   1, 0, -1
//   /subject, /sample_id  strings [K]                            /view int8 [K]    -1 CPC, i Kinect
//   i /best_hypothesis_deg, /frontal_deg float32 [K]               /candidate, /hypotheses int64
//   [K] root attributes: cylhon_store = "scores", model, git_commit, cylhon_version, + the caller's
#pragma once

#include <string>
#include <vector>

#include "classify/candidate_scores.h"
#include "io/stores.h"

namespace cylhon {

struct ScoreSet {
  std::vector<CandidateScore> scores;
  StoreAttributes attributes;  // e.g. "model" (its path), "descriptors" (the input store)
};

void WriteScores(const std::string& path, const ScoreSet& set);
/// \brief Reads scores.h5; throws cylhon::Error naming the file and dataset when it is not one.
ScoreSet ReadScores(const std::string& path);

}  // namespace cylhon
