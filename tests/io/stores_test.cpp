#include "io/stores.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

CandidateSet MakeCandidates() {
  CandidateSet set;
  Rng rng(SeedFor(3, "candidates"));
  std::normal_distribution<float> normal(0.f, 1.f);
  for (int k = 0; k < 4; ++k) {
    Candidate candidate;
    for (int i = 0; i < 10 + 7 * k; ++i) {
      candidate.points_in_world.emplace_back(normal(rng), normal(rng), std::abs(normal(rng)));
      candidate.normals_in_world.push_back(Eigen::Vector3f(normal(rng), normal(rng), normal(rng)).normalized());
    }
    candidate.view = k == 0 ? -1 : k;
    candidate.sample_id = "s0001/" + std::to_string(k);
    candidate.label = k % 2;
    candidate.subject = k % 2 ? "Reallusion/Anna" : "default/lamp";
    candidate.frontal_deg = k % 2 ? 45.f * k : NAN;
    set.candidates.push_back(candidate);
  }
  set.candidates.push_back(Candidate());  // an empty cloud is stored too
  set.attributes["reconstruct_options"] = "voxel_m = 0.01\n";
  return set;
}

DescriptorSet MakeDescriptors(int rows, int dimension) {
  DescriptorSet set;
  set.dimension = dimension;
  for (int r = 0; r < rows; ++r) {
    for (int d = 0; d < dimension; ++d) set.descriptors.push_back(0.001f * (r * dimension + d));
    set.label.push_back(r % 2);
    set.subject.push_back("subject" + std::to_string(r / 4));
    set.view.push_back(-1);
    set.hypothesis_deg.push_back(90.f * (r % 4));
    set.true_front.push_back(r % 5 == 0);
    set.frontal_deg.push_back(r % 2 ? 10.f * r : NAN);
    set.sample_id.push_back("s/" + std::to_string(r));
    set.candidate.push_back(r / 4);
  }
  set.attributes["descriptor_options"] = "radius_m = 0.5\n";
  return set;
}

TEST(Stores, CandidatesRoundTrip) {
  testing::TempDir dir("stores_candidates");
  const CandidateSet written = MakeCandidates();
  WriteCandidates(dir.File("candidates.h5"), written);
  const CandidateSet read = ReadCandidates(dir.File("candidates.h5"));
  ASSERT_EQ(read.candidates.size(), written.candidates.size());
  for (size_t k = 0; k < read.candidates.size(); ++k) {
    const Candidate &a = written.candidates[k], &b = read.candidates[k];
    ASSERT_EQ(a.points_in_world.size(), b.points_in_world.size());
    for (size_t i = 0; i < a.points_in_world.size(); ++i) {
      EXPECT_EQ(a.points_in_world[i], b.points_in_world[i]);
      EXPECT_EQ(a.normals_in_world[i], b.normals_in_world[i]);
    }
    EXPECT_EQ(a.view, b.view);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.subject, b.subject);
    EXPECT_EQ(a.sample_id, b.sample_id);
    EXPECT_EQ(std::isnan(a.frontal_deg), std::isnan(b.frontal_deg));
  }
  EXPECT_EQ(read.attributes.at("reconstruct_options"), "voxel_m = 0.01\n");
  EXPECT_EQ(read.attributes.at("cylhon_store"), "candidates");
  EXPECT_TRUE(read.attributes.count("git_commit"));
  EXPECT_EQ(StoreKind(dir.File("candidates.h5")), "candidates");
}

TEST(Stores, DescriptorsRoundTripAndSameBytes) {
  testing::TempDir dir("stores_descriptors");
  const DescriptorSet written = MakeDescriptors(300, 40);
  WriteDescriptors(dir.File("a.h5"), written);
  WriteDescriptors(dir.File("b.h5"), written);
  const DescriptorSet read = ReadDescriptors(dir.File("a.h5"));
  EXPECT_EQ(read.dimension, 40);
  EXPECT_EQ(read.descriptors, written.descriptors);
  EXPECT_EQ(read.subject, written.subject);
  EXPECT_EQ(read.true_front, written.true_front);
  EXPECT_EQ(read.candidate, written.candidate);
  // Same data => same bytes (no modification times in the file).
  std::stringstream a, b;
  a << std::ifstream(dir.File("a.h5"), std::ios::binary).rdbuf();
  b << std::ifstream(dir.File("b.h5"), std::ios::binary).rdbuf();
  EXPECT_EQ(a.str(), b.str());
  EXPECT_THROW(ReadCandidates(dir.File("a.h5")), Error);  // a descriptors store is not a candidates one
}

TEST(Stores, EmptyDescriptorSetRoundTrips) {
  testing::TempDir dir("stores_empty");
  WriteDescriptors(dir.File("e.h5"), MakeDescriptors(0, 8));
  EXPECT_EQ(ReadDescriptors(dir.File("e.h5")).rows(), 0u);
}

// A real client: Debian's h5py reads what we wrote (shape, dtype, attributes).
TEST(Stores, H5pyReadsOurStores) {
  std::string output;
  if (testing::RunCommand("/usr/bin/python3 -c 'import h5py'", &output) != 0) {
    GTEST_SKIP() << "Debian python3-h5py (/usr/bin/python3) is not installed (scripts/install_deps.sh installs it)";
  }
  testing::TempDir dir("stores_h5py");
  WriteDescriptors(dir.File("d.h5"), MakeDescriptors(12, 40));
  WriteCandidates(dir.File("c.h5"), MakeCandidates());
  const std::string script =
      "import h5py\n"
      "d = h5py.File('" + dir.File("d.h5") + "', 'r')\n"
      "print(d['descriptors'].shape, d['descriptors'].dtype, d['label'].dtype, d.attrs['cylhon_store'])\n"
      "print(d['subject'][3].decode(), d['true_front'][5], d['descriptors'].compression)\n"
      "c = h5py.File('" + dir.File("c.h5") + "', 'r')\n"
      "print(c['points'].shape, c['offsets'][:].tolist(), c['view'][:].tolist())\n";
  std::ofstream(dir.File("read.py")) << script;
  ASSERT_EQ(testing::RunCommand("/usr/bin/python3 " + dir.File("read.py"), &output), 0) << output;
  EXPECT_NE(output.find("(12, 40) float32 int8 descriptors"), std::string::npos) << output;
  EXPECT_NE(output.find("subject0 1 gzip"), std::string::npos) << output;
  EXPECT_NE(output.find("(82, 3) [0, 10, 27, 51, 82, 82] [-1, 1, 2, 3, -1]"), std::string::npos) << output;
}

}  // namespace
}  // namespace cylhon
