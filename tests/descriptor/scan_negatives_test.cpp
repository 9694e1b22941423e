// The scan's negatives (descriptor/scan_negatives.h): off-centre cylinders on people as object
// rows.
#include "descriptor/scan_negatives.h"

#include <gtest/gtest.h>

#include "descriptor/describe.h"
#include "random_cloud.h"

namespace cylhon {
namespace {

CandidateSet TwoPeopleAndABox() {
  CandidateSet set;
  for (int i = 0; i < 3; ++i) {
    const testing::Cloud cloud = testing::RandomCloud(10 + i, 3000, 0.3 * i, -0.5);
    Candidate candidate;
    candidate.points_in_world = cloud.points_in_world;
    candidate.normals_in_world = cloud.normals_in_world;
    candidate.sample_id = "s000" + std::to_string(i) + "/0";
    candidate.label = i == 1 ? 0 : 1;
    candidate.subject = i == 1 ? "box" : "person" + std::to_string(i);
    candidate.frontal_deg = i == 1 ? NAN : 30.0f;
    set.candidates.push_back(candidate);
  }
  return set;
}

ScanNegativeOptions ThreePerHuman() {
  ScanNegativeOptions options;
  options.per_human = 3;
  options.min_points = 10;
  return options;
}

TEST(ScanNegatives, ShiftedCylindersOfEachPersonAreObjectRowsOfThatPerson) {
  const CandidateSet set = TwoPeopleAndABox();
  const DescriptorOptions descriptor;
  const DescriptorSet rows = DescribeScanNegatives(set, descriptor, ThreePerHuman());
  const size_t hypotheses = HypothesisAngles(descriptor).size();
  ASSERT_EQ(rows.rows(), 2 * 3 * hypotheses);  // two people × three shifts × the hypotheses
  ASSERT_EQ(rows.dimension, descriptor.dimension());
  const CylHon describer(descriptor);
  for (size_t row = 0; row < rows.rows(); ++row) {
    EXPECT_EQ(rows.label[row], 0);
    EXPECT_EQ(rows.true_front[row], 0);
    EXPECT_LT(rows.candidate[row], 0) << "a shifted row must not claim to be a store candidate";
    const size_t person = row < 3 * hypotheses ? 0 : 2;
    EXPECT_EQ(rows.subject[row], set.candidates[person].subject);
    const int k = static_cast<int>((row / hypotheses) % 3);
    EXPECT_EQ(rows.candidate[row], -1 - (16 * static_cast<int64_t>(person) + k));
    EXPECT_EQ(rows.sample_id[row], set.candidates[person].sample_id + "#shift" + std::to_string(k));
    // The row is the descriptor of the cylinder at ShiftedAxes' k-th axis, at its hypothesis.
    const Eigen::Vector2d axis = ShiftedAxes(set.candidates[person], ThreePerHuman())[k];
    PreparedCloud cloud;
    describer.PrepareAt(set.candidates[person].points_in_world,
                        set.candidates[person].normals_in_world, axis, &cloud);
    const std::vector<float> expected = describer.Describe(cloud, rows.hypothesis_deg[row]);
    EXPECT_TRUE(std::equal(expected.begin(), expected.end(), rows.Row(row))) << "row " << row;
  }
}

TEST(ScanNegatives, AxesMissThePersonByTheConfiguredShiftAndRepeat) {
  const CandidateSet set = TwoPeopleAndABox();
  const ScanNegativeOptions options = ThreePerHuman();
  const Candidate& person = set.candidates[0];
  const Eigen::Vector2d centre = CylinderAxisXY(person.points_in_world, person.normals_in_world);
  const std::vector<Eigen::Vector2d> axes = ShiftedAxes(person, options);
  ASSERT_EQ(axes.size(), 3u);
  for (const Eigen::Vector2d& axis : axes) {
    EXPECT_GE((axis - centre).norm(), options.min_shift_m - 1e-9);
    EXPECT_LE((axis - centre).norm(), options.max_shift_m + 1e-9);
  }
  EXPECT_NE(axes[0], axes[1]);
  EXPECT_EQ(axes, ShiftedAxes(person, options));  // same options, same axes
  ScanNegativeOptions other_seed = options;
  other_seed.seed = 2;
  EXPECT_NE(axes[0], ShiftedAxes(person, other_seed)[0]);
}

TEST(ScanNegatives, ShardsNoneAndTooFewPoints) {
  const CandidateSet set = TwoPeopleAndABox();
  const DescriptorOptions descriptor;
  const size_t hypotheses = HypothesisAngles(descriptor).size();
  // A shard gets the rows of the people it owns, the same bytes as in the whole run.
  const DescriptorSet all = DescribeScanNegatives(set, descriptor, ThreePerHuman());
  const DescriptorSet shard =
      DescribeScanNegatives(set, descriptor, ThreePerHuman(), [](size_t i) { return i == 2; });
  ASSERT_EQ(shard.rows(), 3 * hypotheses);
  EXPECT_TRUE(std::equal(shard.descriptors.begin(), shard.descriptors.end(),
                         all.descriptors.begin() + 3 * hypotheses * all.dimension));
  ScanNegativeOptions none = ThreePerHuman();
  none.per_human = 0;
  EXPECT_EQ(DescribeScanNegatives(set, descriptor, none).rows(), 0u);
  ScanNegativeOptions crowded = ThreePerHuman();
  crowded.min_points = 100000;  // no shifted cylinder holds that many: no rows
  int64_t shifts = -1;
  EXPECT_EQ(DescribeScanNegatives(set, descriptor, crowded, {}, &shifts).rows(), 0u);
  EXPECT_EQ(shifts, 0);
  ScanNegativeOptions reversed = ThreePerHuman();
  reversed.min_shift_m = 0.8;
  EXPECT_NE(reversed.Check(), "");
}

}  // namespace
}  // namespace cylhon
