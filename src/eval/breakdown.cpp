#include "eval/breakdown.h"

#include <cmath>
#include <map>

#include "core/error.h"

namespace cylhon {

std::string PoseFamilyOf(const std::string& pose) {
  if (pose.empty()) return "unlabelled";
  if (pose.rfind("bvh-", 0) == 0 || pose == "bvh") return "bvh";
  return pose;
}

const std::vector<std::string>& VisibilityBins() {
  static const std::vector<std::string> bins = {"<0.4",    "0.4-0.6", "0.6-0.8",
                                                "0.8-0.9", ">=0.9",   "unmeasured"};
  return bins;
}

std::string VisibilityBinOf(double visible_fraction) {
  const auto& bins = VisibilityBins();
  if (std::isnan(visible_fraction)) return bins[5];
  if (visible_fraction < 0.4) return bins[0];
  if (visible_fraction < 0.6) return bins[1];
  if (visible_fraction < 0.8) return bins[2];
  if (visible_fraction < 0.9) return bins[3];
  return bins[4];
}

std::vector<BreakdownSubset> BreakdownSubsets(const std::vector<ItemDifficulty>& items,
                                              const std::string& dimension) {
  CYLHON_CHECK(dimension == "pose" || dimension == "visibility");
  std::vector<size_t> negatives;
  std::map<std::string, std::vector<size_t>> people;  // group -> human items
  for (size_t i = 0; i < items.size(); ++i) {
    if (!items[i].is_human) {
      negatives.push_back(i);
      continue;
    }
    people[dimension == "pose" ? PoseFamilyOf(items[i].pose)
                               : VisibilityBinOf(items[i].visible_fraction)]
        .push_back(i);
  }
  std::vector<std::string> order;
  if (dimension == "pose") {
    for (const auto& [group, members] : people) order.push_back(group);
  } else {
    for (const std::string& bin : VisibilityBins())
      if (people.count(bin)) order.push_back(bin);
  }
  std::vector<BreakdownSubset> subsets;
  for (const std::string& group : order) {
    BreakdownSubset subset;
    subset.dimension = dimension;
    subset.group = group;
    const std::vector<size_t>& members = people[group];
    // Items in their original order: the people of the group merged with every negative.
    size_t p = 0, n = 0;
    while (p < members.size() || n < negatives.size()) {
      const bool take_person =
          n == negatives.size() || (p < members.size() && members[p] < negatives[n]);
      subset.items.push_back(take_person ? members[p++] : negatives[n++]);
    }
    subset.people = static_cast<int64_t>(members.size());
    subset.negatives = static_cast<int64_t>(negatives.size());
    subsets.push_back(std::move(subset));
  }
  return subsets;
}

}  // namespace cylhon
