// Breakdown subsets: each is the people of one pose family or visibility bin plus every negative,
// in the items' order, with the right counts; bins at their stated edges; BVH poses one family.
#include "eval/breakdown.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

namespace cylhon {
namespace {

ItemDifficulty Person(const std::string& pose, double visible) { return {true, pose, visible}; }
ItemDifficulty Object() { return {false, "", NAN}; }

TEST(Breakdown, VisibilityBinsAtTheirEdges) {
  EXPECT_EQ(VisibilityBinOf(0.0), "<0.4");
  EXPECT_EQ(VisibilityBinOf(0.3999), "<0.4");
  EXPECT_EQ(VisibilityBinOf(0.4), "0.4-0.6");
  EXPECT_EQ(VisibilityBinOf(0.6), "0.6-0.8");
  EXPECT_EQ(VisibilityBinOf(0.8), "0.8-0.9");
  EXPECT_EQ(VisibilityBinOf(0.8999), "0.8-0.9");
  EXPECT_EQ(VisibilityBinOf(0.9), ">=0.9");
  EXPECT_EQ(VisibilityBinOf(1.0), ">=0.9");
  EXPECT_EQ(VisibilityBinOf(NAN), "unmeasured");
  EXPECT_EQ(PoseFamilyOf("bvh-sit01"), "bvh");
  EXPECT_EQ(PoseFamilyOf("walking"), "walking");
  EXPECT_EQ(PoseFamilyOf(""), "unlabelled");
}

TEST(Breakdown, EachSubsetIsOneGroupsPeoplePlusAllNegatives) {
  // Interleaved people and objects, the way a test set holds them.
  const std::vector<ItemDifficulty> items = {Person("walking", 0.95),
                                             Object(),
                                             Person("sitting", 0.5),
                                             Person("walking", 0.7),
                                             Object(),
                                             Person("bvh-wave", 0.95),
                                             Object(),
                                             Person("bvh-sit01", 0.3),
                                             Person("", NAN)};
  const std::vector<size_t> negatives = {1, 4, 6};

  const auto poses = BreakdownSubsets(items, "pose");
  std::map<std::string, int64_t> people;
  for (const BreakdownSubset& subset : poses) {
    EXPECT_EQ(subset.dimension, "pose");
    EXPECT_EQ(subset.negatives, 3);
    people[subset.group] = subset.people;
    // Every negative, every person of the group, nothing else, in the items' order.
    std::set<size_t> persons;
    for (size_t i : subset.items) {
      if (items[i].is_human) {
        EXPECT_EQ(PoseFamilyOf(items[i].pose), subset.group);
        persons.insert(i);
      }
    }
    EXPECT_EQ(static_cast<int64_t>(persons.size()), subset.people);
    EXPECT_EQ(subset.items.size(), persons.size() + negatives.size());
    EXPECT_TRUE(std::is_sorted(subset.items.begin(), subset.items.end()));
    for (size_t n : negatives)
      EXPECT_NE(std::find(subset.items.begin(), subset.items.end(), n), subset.items.end());
  }
  EXPECT_EQ(people, (std::map<std::string, int64_t>{
                        {"bvh", 2}, {"sitting", 1}, {"unlabelled", 1}, {"walking", 2}}));
  EXPECT_EQ(poses.size(), 4u);  // sorted by name
  EXPECT_EQ(poses.front().group, "bvh");

  const auto bins = BreakdownSubsets(items, "visibility");
  std::vector<std::string> groups;
  for (const BreakdownSubset& subset : bins) {
    groups.push_back(subset.group);
    EXPECT_EQ(subset.negatives, 3);
  }
  // Bins in increasing visibility; the empty one (0.8-0.9) left out.
  EXPECT_EQ(groups,
            (std::vector<std::string>{"<0.4", "0.4-0.6", "0.6-0.8", ">=0.9", "unmeasured"}));
  EXPECT_EQ(bins[3].people, 2);
  EXPECT_EQ(bins[3].items, (std::vector<size_t>{0, 1, 4, 5, 6}));
}

TEST(Breakdown, NoPeopleNoSubsets) {
  EXPECT_TRUE(BreakdownSubsets({Object(), Object()}, "pose").empty());
  EXPECT_TRUE(BreakdownSubsets({}, "visibility").empty());
}

}  // namespace
}  // namespace cylhon
