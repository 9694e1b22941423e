#include "classify/subject_folds.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "core/rng.h"

namespace cylhon {
namespace {

TEST(SubjectGroupedFolds, NoSubjectInTwoFoldsOverRandomInputs) {
  Rng rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const int humans = 1 + trial % 9;
    const int objects = 1 + (trial * 7) % 11;
    const int folds = 2 + trial % 6;
    std::uniform_int_distribution<int> rows_per_subject(1, 12);
    std::vector<std::string> groups;
    std::vector<int> classes;
    for (int s = 0; s < humans + objects; ++s) {
      const bool human = s < humans;
      const int count = rows_per_subject(rng);
      for (int r = 0; r < count; ++r) {
        groups.push_back((human ? "person" : "asset") + std::to_string(s));
        classes.push_back(human ? 1 : 0);
      }
    }
    // Shuffle the items so groups are not contiguous.
    std::vector<size_t> order(groups.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> shuffled_groups;
    std::vector<int> shuffled_classes;
    for (size_t i : order) {
      shuffled_groups.push_back(groups[i]);
      shuffled_classes.push_back(classes[i]);
    }
    const std::vector<int> fold_of =
        SubjectGroupedFolds(shuffled_groups, shuffled_classes, folds, trial);
    ASSERT_EQ(fold_of.size(), shuffled_groups.size());

    std::map<std::string, std::set<int>> folds_of_group;
    std::map<int, std::set<int>> classes_in_fold;
    for (size_t i = 0; i < fold_of.size(); ++i) {
      folds_of_group[shuffled_groups[i]].insert(fold_of[i]);
      classes_in_fold[fold_of[i]].insert(shuffled_classes[i]);
    }
    for (const auto& [group, group_folds] : folds_of_group) {
      EXPECT_EQ(group_folds.size(), 1u) << "subject " << group << " is in several folds";
    }
    // Every fold used, none beyond k or the number of subjects.
    const int expected_folds = std::min(folds, humans + objects);
    EXPECT_EQ(static_cast<int>(classes_in_fold.size()), expected_folds);
    for (const auto& [fold, fold_classes] : classes_in_fold) {
      EXPECT_GE(fold, 0);
      EXPECT_LT(fold, expected_folds);
      // With at least k subjects of each class, every fold holds both.
      if (humans >= folds && objects >= folds) {
        EXPECT_EQ(fold_classes.size(), 2u) << "fold " << fold;
      }
    }
    EXPECT_EQ(fold_of, SubjectGroupedFolds(shuffled_groups, shuffled_classes, folds, trial));
  }
}

TEST(SubjectGroupedFolds, ItemsWithoutSubjectAreTheirOwnGroups) {
  const std::vector<std::string> groups = {"", "", "", "a", "a"};
  EXPECT_EQ(CountGroups(groups), 4);
  const std::vector<int> fold_of = SubjectGroupedFolds(groups, {0, 0, 0, 1, 1}, 4, 1);
  EXPECT_EQ(fold_of[3], fold_of[4]);
  EXPECT_EQ(std::set<int>(fold_of.begin(), fold_of.end()).size(), 4u);
}

}  // namespace
}  // namespace cylhon
