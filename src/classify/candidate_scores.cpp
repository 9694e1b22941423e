#include "classify/candidate_scores.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <thread>
#include <utility>

#include "core/error.h"

namespace cylhon {

std::vector<double> ScoreRows(const SvmModel& model, const DescriptorSet& set, int threads) {
  std::vector<double> scores(set.rows(), NAN);
  // Chunks of kChunkRows consecutive rows, each chunk's scored rows one SvmModel::Scores batch (an
  // RBF model's matrix product); the chunks are fixed by row index, so the batches and hence the
  // scores do not depend on the thread count.
  constexpr size_t kChunkRows = 64;
  const size_t chunks = (set.rows() + kChunkRows - 1) / kChunkRows;
  const size_t dimension = size_t(std::max(set.dimension, 0));
  std::atomic<size_t> next{0};
  auto worker = [&] {
    std::vector<float> rows;
    std::vector<size_t> which;
    std::vector<double> batch;
    for (size_t chunk = next++; chunk < chunks; chunk = next++) {
      rows.clear();
      which.clear();
      const size_t end = std::min(set.rows(), (chunk + 1) * kChunkRows);
      for (size_t row = chunk * kChunkRows; row < end; ++row) {
        if (set.true_front[row] != 0) continue;
        which.push_back(row);
        rows.insert(rows.end(), set.Row(row), set.Row(row) + dimension);
      }
      batch.resize(which.size());
      model.Scores(rows.data(), static_cast<int>(which.size()), set.dimension, batch.data());
      for (size_t i = 0; i < which.size(); ++i) scores[which[i]] = batch[i];
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(worker);
  worker();
  for (std::thread& thread : workers) thread.join();
  return scores;
}

std::vector<CandidateScore> ScoreCandidates(const DescriptorSet& set,
                                            const std::vector<double>& row_scores) {
  CYLHON_CHECK(row_scores.size() == set.rows());
  std::vector<CandidateScore> scores;
  std::map<std::pair<int64_t, int>, size_t> index_of;
  for (size_t row = 0; row < set.rows(); ++row) {
    if (set.true_front[row] != 0 || std::isnan(row_scores[row])) continue;
    const auto key = std::make_pair(set.candidate[row], static_cast<int>(set.view[row]));
    auto [found, inserted] = index_of.emplace(key, scores.size());
    if (inserted) {
      CandidateScore score;
      score.candidate = set.candidate[row];
      score.view = set.view[row];
      score.sample_id = set.sample_id[row];
      score.subject = set.subject[row];
      score.label = set.label[row];
      score.frontal_deg = set.frontal_deg[row];
      score.score = -1.0;
      scores.push_back(score);
    }
    CandidateScore& score = scores[found->second];
    ++score.hypotheses;
    if (row_scores[row] > score.score) {
      score.score = row_scores[row];
      score.best_hypothesis_deg = set.hypothesis_deg[row];
    }
  }
  return scores;
}

std::vector<CandidateScore> MaxOverViews(const std::vector<CandidateScore>& scores) {
  std::vector<CandidateScore> best;
  // Each Kinect's part of a cluster is its own candidate in candidates.h5, so the candidate index
  // does not join them. Label matching gives a frame's subject to exactly one cluster, so a labelled
  // cluster's parts share (sample, subject); an unlabelled part (remnant) stays on its own.
  std::map<std::pair<std::string, std::string>, size_t> index_of;
  for (const CandidateScore& score : scores) {
    if (score.view < 1) continue;
    const std::string cluster =
        score.label != -1 && !score.subject.empty() ? "subject:" + score.subject
                                                     : "candidate:" + std::to_string(score.candidate);
    auto [found, inserted] =
        index_of.emplace(std::make_pair(score.sample_id, cluster), best.size());
    if (inserted) {
      best.push_back(score);
      best.back().view = 0;
    } else if (score.score > best[found->second].score) {
      CandidateScore& kept = best[found->second];
      kept.score = score.score;
      kept.best_hypothesis_deg = score.best_hypothesis_deg;
      kept.hypotheses = score.hypotheses;
    }
  }
  return best;
}

}  // namespace cylhon
