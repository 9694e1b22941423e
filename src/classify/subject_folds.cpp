#include "classify/subject_folds.h"

#include <algorithm>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// The group key of item i: its subject, or a key of its own when it has none.
std::string GroupKey(const std::vector<std::string>& groups, size_t i) {
  return groups[i].empty() ? "\x01item" + std::to_string(i) : groups[i];
}

}  // namespace

int CountGroups(const std::vector<std::string>& groups) {
  std::map<std::string, int> seen;
  for (size_t i = 0; i < groups.size(); ++i) seen[GroupKey(groups, i)] = 1;
  return static_cast<int>(seen.size());
}

std::vector<int> SubjectGroupedFolds(const std::vector<std::string>& groups,
                                     const std::vector<int>& classes, int folds, uint64_t seed) {
  CYLHON_CHECK(groups.size() == classes.size());
  CYLHON_CHECK(folds >= 1);
  // Items per group, and each group's class (the class of its first item).
  std::map<std::string, std::vector<size_t>> members;
  std::map<std::string, int> group_class;
  for (size_t i = 0; i < groups.size(); ++i) {
    const std::string key = GroupKey(groups, i);
    members[key].push_back(i);
    group_class.emplace(key, classes[i]);
  }
  const int fold_count = std::max(1, std::min<int>(folds, static_cast<int>(members.size())));

  std::vector<int> fold_of(groups.size(), -1);
  std::vector<int64_t> items_in_fold(fold_count, 0);
  Rng rng(seed);
  std::vector<int> class_order;
  for (const auto& [key, item_class] : group_class) class_order.push_back(item_class);
  std::sort(class_order.begin(), class_order.end(), std::greater<int>());
  class_order.erase(std::unique(class_order.begin(), class_order.end()), class_order.end());

  for (int item_class : class_order) {
    std::vector<std::string> keys;
    for (const auto& [key, group_item_class] : group_class) {
      if (group_item_class == item_class) keys.push_back(key);
    }
    std::shuffle(keys.begin(), keys.end(), rng);
    // Largest groups first balances the folds; the shuffle breaks ties between equal sizes.
    std::stable_sort(keys.begin(), keys.end(), [&](const std::string& a, const std::string& b) {
      return members[a].size() > members[b].size();
    });
    std::vector<int64_t> class_items_in_fold(fold_count, 0);
    for (const std::string& key : keys) {
      // The fold with the fewest items of this class; among those, the fewest items overall (so no
      // fold stays empty while there are groups left).
      int fold = 0;
      for (int candidate = 1; candidate < fold_count; ++candidate) {
        if (std::make_pair(class_items_in_fold[candidate], items_in_fold[candidate]) <
            std::make_pair(class_items_in_fold[fold], items_in_fold[fold])) {
          fold = candidate;
        }
      }
      for (size_t item : members[key]) fold_of[item] = fold;
      class_items_in_fold[fold] += static_cast<int64_t>(members[key].size());
      items_in_fold[fold] += static_cast<int64_t>(members[key].size());
    }
  }
  return fold_of;
}

}  // namespace cylhon
