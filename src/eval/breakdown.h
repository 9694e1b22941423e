// Metrics broken down by difficulty (labels.csv): which people a pose family or a visibility bin
// holds. A breakdown subset is the people of one group plus ALL negatives (objects), so precision,
// recall, F and AUC keep their meaning (recall: of these people; precision and AUC: against every
// object the detector could confuse them with). Pure functions: no disk.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace cylhon {

/// \brief What the breakdown knows of one scored item (a candidate, or one Kinect's part of it).
struct ItemDifficulty {
  bool is_human = false;
  std::string pose;               // labels.csv `pose` ("" when unknown)
  double visible_fraction = NAN;  // labels.csv `visible_fraction` (NaN when unmeasured)
};

/// \brief The pose family of a labels.csv `pose`: the generated families and the Sweet Home 3D
/// poses as written ("standing", "sitting", ...); every BVH pose ("bvh-<file>") is one family
/// "bvh" (15 files would split a 64-person test set into groups of a few); "" -> "unlabelled".
std::string PoseFamilyOf(const std::string& pose);

/// \brief The visibility bin of a visible fraction: "<0.4", "0.4-0.6", "0.6-0.8", "0.8-0.9",
/// ">=0.9" (lower bounds inclusive); NaN -> "unmeasured".
std::string VisibilityBinOf(double visible_fraction);
/// \brief The bins in increasing visibility, "unmeasured" last.
const std::vector<std::string>& VisibilityBins();

/// \brief One subset: the people of a group and all negatives.
struct BreakdownSubset {
  std::string dimension;      // "pose" or "visibility"
  std::string group;          // a family ("walking") or a bin ("0.6-0.8")
  std::vector<size_t> items;  // indices into the items, in their order
  int64_t people = 0;         // humans among `items`
  int64_t negatives = 0;      // objects among `items` (all of them)
};

/// \brief The subsets of `dimension` ("pose": one per family, sorted by name; "visibility": one
/// per non-empty bin, in VisibilityBins() order). Groups without a person are left out.
std::vector<BreakdownSubset> BreakdownSubsets(const std::vector<ItemDifficulty>& items,
                                              const std::string& dimension);

}  // namespace cylhon
