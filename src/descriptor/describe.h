// The describe stage: a CandidateSet -> a DescriptorSet (DESIGN §4.4), no disk access.
//
// Rows, per described candidate in candidate order: one per orientation hypothesis
// (HypothesisAngles, true_front = 0), then, for a human (label 1) with a finite frontal_deg and
// true_front_rows on, one more at hypothesis_deg = frontal_deg with true_front = 1. Training uses
// the true-front rows for humans and the hypothesis rows for objects; evaluation the hypothesis
// rows only.
//
// Skips (counted in DescribeStats, never an error): candidates of views not selected, candidates
// not owned by the shard, candidates with fewer than min_points valid points inside the cylinder
// (e.g. empty, all NaN, or entirely outside). Errors (cylhon::Error): a candidate with points but a
// different number of normals (e.g. a store written without normals).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "descriptor/descriptor.h"
#include "io/stores.h"

namespace cylhon {

/// \brief What describing a set did (logged by the CLI).
struct DescribeStats {
  int64_t candidates = 0;            // in the input set
  int64_t described = 0;             // candidates that produced rows
  int64_t skipped_view = 0;          // view not selected by [descriptor] views
  int64_t skipped_shard = 0;         // owned by another shard
  int64_t skipped_too_few = 0;       // fewer than min_points valid points inside the cylinder
  int64_t humans_without_front = 0;  // humans with NaN frontal_deg: no true-front row
  int64_t rows = 0;
  int64_t points_inside = 0;
  int64_t points_outside = 0;   // ignored: outside the cylinder
  int64_t points_invalid = 0;   // ignored: non-finite point or normal
  std::string Summary() const;  // one line
};

/// \brief Whether [descriptor] views = `views` describes a candidate of `view` (−1: CPC).
bool DescribesView(DescribeViews views, int view);

/// \brief Describes every candidate `owns(i)` accepts (all when empty). Throws cylhon::Error for a
/// candidate whose normals do not match its points; `source` names the input in that message.
DescriptorSet DescribeCandidates(const CandidateSet& set, const DescriptorOptions& options,
                                 const std::function<bool(size_t)>& owns = {},
                                 DescribeStats* stats = nullptr,
                                 const std::string& source = "candidates");

/// \brief Store attributes of the descriptor options: "descriptor_options" (the [descriptor] text),
/// "descriptor.<key>" per key, "block_order", "dimension", "faces", "face_normals".
StoreAttributes DescriptorAttributes(const DescriptorOptions& options);

}  // namespace cylhon
