// MergeStores (io/merge.h): shard stores of `describe` / `reconstruct --shard K/N`, made in memory the way
// those stages split their work, merge into a file byte-identical to the single run's store; merges
// that would not equal a single run (overlap, missing shards, other options, mixed kinds) are refused.
#include "io/merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>

#include "core/error.h"
#include "core/rng.h"
#include "core/run_options.h"
#include "io/recording.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A single run's descriptors: candidates 0..candidates-1, some with several rows, some skipped (as
// describe skips candidates with too few points), as describe writes them: by candidate index.
DescriptorSet RandomDescriptors(uint64_t seed, int candidates, int dimension) {
  Rng rng(seed);
  std::uniform_real_distribution<float> value(0, 1);
  std::uniform_int_distribution<int> rows_per_candidate(0, 3);  // 0 = skipped
  DescriptorSet set;
  set.dimension = dimension;
  for (int c = 0; c < candidates; ++c) {
    const int rows = rows_per_candidate(rng);
    for (int r = 0; r < rows; ++r) {
      for (int d = 0; d < dimension; ++d) set.descriptors.push_back(value(rng));
      set.label.push_back(static_cast<int8_t>(c % 3 - 1));
      set.subject.push_back(c % 3 == 2 ? "subject" + std::to_string(c % 5) : "");
      set.view.push_back(static_cast<int8_t>(r % 2 == 0 ? -1 : 1 + r % 4));
      set.hypothesis_deg.push_back(90.0f * r);
      set.true_front.push_back(static_cast<int8_t>(r == rows - 1 && c % 3 == 2));
      set.frontal_deg.push_back(c % 3 == 2 ? 360.0f * value(rng) : NAN);
      set.sample_id.push_back("s" + std::to_string(c / 4) + "/" + std::to_string(c % 4));
      set.candidate.push_back(c);
    }
  }
  set.attributes = {{"descriptor_options", "radius_m = 0.5"}, {"source_candidates", "candidates.h5"}};
  return set;
}

// What `describe --shard K/N` writes: the rows of the candidates it owns.
DescriptorSet DescriptorShard(const DescriptorSet& all, const Shard& shard) {
  DescriptorSet part;
  part.dimension = all.dimension;
  for (size_t row = 0; row < all.rows(); ++row) {
    if (!shard.Owns(static_cast<size_t>(all.candidate[row]))) continue;
    part.descriptors.insert(part.descriptors.end(), all.Row(row), all.Row(row) + all.dimension);
    part.label.push_back(all.label[row]);
    part.subject.push_back(all.subject[row]);
    part.view.push_back(all.view[row]);
    part.hypothesis_deg.push_back(all.hypothesis_deg[row]);
    part.true_front.push_back(all.true_front[row]);
    part.frontal_deg.push_back(all.frontal_deg[row]);
    part.sample_id.push_back(all.sample_id[row]);
    part.candidate.push_back(all.candidate[row]);
  }
  part.attributes = all.attributes;
  part.attributes["shard"] = shard.ToString();
  return part;
}

struct Frame {
  std::string session;
  int frame;
  std::vector<Candidate> candidates;  // a CPC cluster and its per-Kinect views, or none
};

// A single reconstruct run over `sessions` (in recording.ini order), frames numbered across sessions.
std::vector<Frame> RandomFrames(uint64_t seed, const std::vector<std::string>& sessions, int frames_per_session) {
  Rng rng(seed);
  std::uniform_real_distribution<float> coordinate(-1, 1);
  std::uniform_int_distribution<int> clusters(0, 2), points(0, 20);
  std::vector<Frame> frames;
  for (const std::string& session : sessions) {
    for (int f = 0; f < frames_per_session; ++f) {
      Frame frame{session, f, {}};
      const int count = clusters(rng);
      for (int c = 0; c < count; ++c) {
        for (int view = -1; view <= 2; ++view) {
          if (view == 0) continue;
          Candidate candidate;
          const int n = points(rng);
          for (int i = 0; i < n; ++i) {
            candidate.points_in_world.emplace_back(coordinate(rng), coordinate(rng), 1 + coordinate(rng));
            candidate.normals_in_world.push_back(Eigen::Vector3f(coordinate(rng), coordinate(rng), 1).normalized());
          }
          candidate.view = view;
          candidate.sample_id = session + "/" + std::to_string(f);
          candidate.label = c == 0 ? 1 : 0;
          candidate.subject = c == 0 ? "p" + std::to_string(f % 3) : "box";
          candidate.frontal_deg = c == 0 ? 10.0f * f : NAN;
          frame.candidates.push_back(candidate);
        }
      }
      frames.push_back(frame);
    }
  }
  return frames;
}

CandidateSet CandidateShard(const std::vector<Frame>& frames, const Shard& shard, const std::string& recording) {
  CandidateSet set;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!shard.Owns(i)) continue;
    set.candidates.insert(set.candidates.end(), frames[i].candidates.begin(), frames[i].candidates.end());
  }
  set.attributes = {{"reconstruct_options", "voxel_m = 0.01"}, {"source_recording", recording},
                    {"shard", shard.ToString()}};
  return set;
}

std::vector<std::string> WriteDescriptorShards(const testing::TempDir& dir, const DescriptorSet& all, int count) {
  std::vector<std::string> paths;
  for (int k = 1; k <= count; ++k) {
    paths.push_back(dir.File("descriptors." + std::to_string(k) + "of" + std::to_string(count) + ".h5"));
    WriteDescriptors(paths.back(), DescriptorShard(all, Shard{k, count}));
  }
  return paths;
}

void ExpectMergeError(const std::vector<std::string>& shards, const std::string& out, const std::string& words) {
  try {
    MergeStores(shards, out);
    ADD_FAILURE() << "merge accepted shards it should refuse (expected: " << words << ")";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "a refused merge wrote " << out;
}

TEST(MergeStores, DescriptorShardsEqualTheSingleRunByteForByte) {
  testing::TempDir dir("merge_descriptors");
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const DescriptorSet all = RandomDescriptors(seed, 17, 5);
    DescriptorSet single = DescriptorShard(all, Shard{1, 1});
    const std::string single_path = dir.File("single.h5");
    WriteDescriptors(single_path, single);
    for (int count : {1, 2, 3, 5}) {
      std::vector<std::string> shards = WriteDescriptorShards(dir, all, count);
      std::shuffle(shards.begin(), shards.end(), Rng(seed + count));  // the order given does not matter
      const std::string merged = dir.File("merged.h5");
      MergeStores(shards, merged);
      EXPECT_EQ(Bytes(merged), Bytes(single_path)) << "seed " << seed << ", " << count << " shards";
      EXPECT_EQ(ReadDescriptors(merged).attributes.at("shard"), "1/1");
      std::filesystem::remove(merged);
    }
  }
}

TEST(MergeStores, CandidateShardsEqualTheSingleRunByteForByte) {
  testing::TempDir dir("merge_candidates");
  // recording.ini lists the sessions out of name order: the merge follows the recording, not the names.
  const std::string recording = dir.File("recording");
  std::filesystem::create_directories(recording);
  RecordingInfo info;
  info.sessions = {"s0002", "s0000", "s0001"};
  WriteRecordingInfo(recording, info);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const std::vector<Frame> frames = RandomFrames(seed, info.sessions, 4);
    const std::string single_path = dir.File("single.h5");
    WriteCandidates(single_path, CandidateShard(frames, Shard{1, 1}, recording));
    for (int count : {2, 3, 7}) {
      std::vector<std::string> shards;
      for (int k = count; k >= 1; --k) {
        shards.push_back(dir.File("candidates." + std::to_string(k) + ".h5"));
        WriteCandidates(shards.back(), CandidateShard(frames, Shard{k, count}, recording));
      }
      const std::string merged = dir.File("merged.h5");
      MergeStores(shards, merged);
      EXPECT_EQ(Bytes(merged), Bytes(single_path)) << "seed " << seed << ", " << count << " shards";
      std::filesystem::remove(merged);
    }
  }
}

TEST(MergeStores, RefusesOverlappingShards) {
  testing::TempDir dir("merge_overlap");
  const DescriptorSet all = RandomDescriptors(7, 12, 3);
  const auto shards = WriteDescriptorShards(dir, all, 2);
  ExpectMergeError({shards[0], shards[1], shards[0]}, dir.File("out.h5"), "given twice");
  // Shard 2/2 relabelled 1/2 ... and the same rows under two shard names.
  DescriptorSet wrong = DescriptorShard(all, Shard{2, 2});
  wrong.attributes["shard"] = "1/2";
  WriteDescriptors(dir.File("wrong.h5"), wrong);
  ExpectMergeError({dir.File("wrong.h5"), shards[1]}, dir.File("out.h5"), "does not belong to shard 1/2");
  // Candidate stores: the same frame in two shards.
  const std::vector<Frame> frames = RandomFrames(3, {"s0000"}, 4);
  CandidateSet first = CandidateShard(frames, Shard{1, 2}, "none");
  CandidateSet second = CandidateShard(frames, Shard{2, 2}, "none");
  second.candidates.push_back(first.candidates.front());
  WriteCandidates(dir.File("c1.h5"), first);
  WriteCandidates(dir.File("c2.h5"), second);
  ASSERT_FALSE(first.candidates.empty());
  ExpectMergeError({dir.File("c1.h5"), dir.File("c2.h5")}, dir.File("out.h5"), "is also in");
}

TEST(MergeStores, RefusesMissingShards) {
  testing::TempDir dir("merge_missing");
  const auto shards = WriteDescriptorShards(dir, RandomDescriptors(2, 10, 4), 3);
  ExpectMergeError({shards[0], shards[2]}, dir.File("out.h5"), "missing 2/3");
  const auto halves = WriteDescriptorShards(dir, RandomDescriptors(2, 10, 4), 2);
  ExpectMergeError({shards[0], halves[1]}, dir.File("out.h5"), "is not one of N = 3");
  // A whole-run store is no shard of anything else.
  DescriptorSet whole = RandomDescriptors(2, 10, 4);
  WriteDescriptors(dir.File("whole.h5"), whole);  // no shard attribute at all
  ExpectMergeError({dir.File("whole.h5")}, dir.File("out.h5"), "no 'shard' attribute");
  EXPECT_THROW(MergeStores({}, dir.File("out.h5")), UsageError);
}

TEST(MergeStores, RefusesShardsOfDifferentOptions) {
  testing::TempDir dir("merge_options");
  const DescriptorSet all = RandomDescriptors(5, 10, 4);
  const auto shards = WriteDescriptorShards(dir, all, 2);
  DescriptorSet other = DescriptorShard(all, Shard{2, 2});
  other.attributes["descriptor_options"] = "radius_m = 0.6";
  WriteDescriptors(dir.File("other.h5"), other);
  ExpectMergeError({shards[0], dir.File("other.h5")}, dir.File("out.h5"), "attribute 'descriptor_options' differs");
  DescriptorSet extra = DescriptorShard(all, Shard{2, 2});
  extra.attributes["config"] = "[descriptor]\nradius_m = 0.5\n";
  WriteDescriptors(dir.File("extra.h5"), extra);
  ExpectMergeError({shards[0], dir.File("extra.h5")}, dir.File("out.h5"), "different attributes");
}

TEST(MergeStores, RefusesMixedKinds) {
  testing::TempDir dir("merge_kinds");
  const auto descriptor_shards = WriteDescriptorShards(dir, RandomDescriptors(4, 6, 2), 2);
  WriteCandidates(dir.File("candidates.h5"), CandidateShard(RandomFrames(4, {"s0000"}, 2), Shard{2, 2}, "none"));
  ExpectMergeError({descriptor_shards[0], dir.File("candidates.h5")}, dir.File("out.h5"), "'candidates' store");
  std::ofstream(dir.File("text.h5")) << "not hdf5\n";
  EXPECT_THROW(MergeStores({descriptor_shards[0], dir.File("text.h5")}, dir.File("out.h5")), Error);
}

}  // namespace
}  // namespace cylhon
