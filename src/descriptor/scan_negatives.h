// Negatives the dense scan meets: the scan puts a cylinder at every floor cell, so
// beside each person it also scores cylinders whose axis misses the person by a few tens of
// centimetres, and those must score low or NMS keeps a second detection next to the person
// (five_people.pcd: one 0.43 m off a person's centre at score 0.63). For each human candidate,
// `per_human` cylinders with the axis shifted from the candidate's centroid by a distance drawn in
// [min_shift_m, max_shift_m] (beyond the 0.3 m a detection may miss a person by) at a random
// azimuth, described over the candidate's own points with every hypothesis, become object rows.
//
// Usage: DescriptorSet rows = DescribeCandidates(set, descriptor);
//        rows.Append(DescribeScanNegatives(set, descriptor, ScanNegativesBinding().Parse(config)));
//
// The rows: label 0, true_front 0, the person's subject (so subject-grouped folds keep them with
// the person), sample_id "<the person's>#shift<k>" and candidate = −1 − (16·c + k) for candidate
// c's k-th shift (negative: not a candidate of the store, so per-candidate scoring never mixes them
// with the person's own rows). The shifts are drawn from [scan_negatives] seed and the sample's id:
// the same options give the same rows in any shard.
#pragma once

#include <functional>
#include <string>

#include "core/config.h"
#include "descriptor/descriptor.h"
#include "io/stores.h"

namespace cylhon {

/// \brief [scan_negatives]: off-centre cylinders on people, as object rows (0: none).
struct ScanNegativeOptions {
  int per_human = 0;          // shifted cylinders per human candidate
  double min_shift_m = 0.35;  // axis shift from the person's centroid, drawn in [min, max] (m)
  double max_shift_m = 0.7;
  int min_points = 100;  // a shifted cylinder holding fewer valid points gives no rows (the scan's
                         // [scan] min_points: such cells are never scored)
  int seed = 1;
  std::string Check() const;
};
const OptionsBinding<ScanNegativeOptions>& ScanNegativesBinding();

/// \brief The per_human shifted axes (world x, y) of one candidate, drawn from the options' seed
/// and the candidate's sample id, view and subject (a cylinder holding too few points is dropped
/// later, so axis k never depends on whether axis k − 1 was kept).
std::vector<Eigen::Vector2d> ShiftedAxes(const Candidate& candidate,
                                         const ScanNegativeOptions& options);

/// \brief The shifted cylinders of every human candidate `owns(i)` accepts (all when empty) in the
/// views [descriptor] selects, in candidate order. `shifts` (optional) counts the cylinders made.
DescriptorSet DescribeScanNegatives(const CandidateSet& set, const DescriptorOptions& descriptor,
                                    const ScanNegativeOptions& options,
                                    const std::function<bool(size_t)>& owns = {},
                                    int64_t* shifts = nullptr);

}  // namespace cylhon
