#include "io/merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/run_options.h"
#include "io/recording.h"

namespace cylhon {
namespace {

// Attributes must agree across shards except these.
bool ShardSpecific(const std::string& key) { return key == "shard"; }

// Checks the shards are 1/N ... N/N once each of one run; returns each path's shard.
std::vector<Shard> CheckShards(const std::vector<std::string>& paths, const std::vector<StoreAttributes>& attributes) {
  std::vector<Shard> shards;
  std::set<int> seen;
  int count = 0;
  for (size_t i = 0; i < paths.size(); ++i) {
    const auto shard_attribute = attributes[i].find("shard");
    if (shard_attribute == attributes[i].end()) throw Error(paths[i] + ": no 'shard' attribute (not a shard output)");
    Shard shard;
    try {
      shard = Shard::Parse(shard_attribute->second);
    } catch (const Error&) {
      throw Error(paths[i] + ": bad 'shard' attribute '" + shard_attribute->second + "'");
    }
    if (i == 0) count = shard.count;
    if (shard.count != count) throw Error(paths[i] + ": shard " + shard.ToString() + " is not one of N = " + std::to_string(count));
    if (!seen.insert(shard.index).second) throw Error(paths[i] + ": shard " + shard.ToString() + " is given twice");
    shards.push_back(shard);
    for (const auto& [key, value] : attributes[0]) {
      if (ShardSpecific(key)) continue;
      const auto other = attributes[i].find(key);
      if ((key == "git_commit" || key == "cylhon_version") && other != attributes[i].end() &&
          other->second != value) {
        // Stale code: results of two code versions are never mixed into one store.
        throw Error(paths[i] + ": written by cylhon " +
                    (key == "git_commit" ? "commit " : "version ") + other->second + ", " +
                    paths[0] + " by " + value +
                    ": shards of different code versions are not merged (rerun the stale shard)");
      }
      if (other == attributes[i].end() || other->second != value) {
        throw Error(paths[i] + ": attribute '" + key + "' differs from " + paths[0] +
                    " (shards of different runs or options)");
      }
    }
    if (attributes[i].size() != attributes[0].size()) {
      throw Error(paths[i] + ": has different attributes from " + paths[0]);
    }
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int k = 1; k <= count; ++k) {
      if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
    }
    throw Error("merge: " + std::to_string(seen.size()) + " of " + std::to_string(count) +
                " shards given (missing " + missing + ")");
  }
  return shards;
}

std::pair<std::string, long> SessionFrame(const std::string& sample_id) {
  const auto slash = sample_id.rfind('/');
  if (slash == std::string::npos) return {sample_id, -1};
  return {sample_id.substr(0, slash), std::strtol(sample_id.c_str() + slash + 1, nullptr, 10)};
}

// A single reconstruct run goes through the sessions in recording.ini order: take that order from the
// source recording when it is readable, else session names sort as written (s0000, s0001, ...).
std::map<std::string, size_t> SessionOrder(const StoreAttributes& attributes) {
  std::map<std::string, size_t> order;
  const auto source = attributes.find("source_recording");
  if (source == attributes.end() || !std::filesystem::is_regular_file(RecordingIniPath(source->second))) {
    return order;
  }
  const RecordingInfo info = ReadRecordingInfo(source->second);
  for (size_t i = 0; i < info.sessions.size(); ++i) order.emplace(info.sessions[i], i);
  return order;
}

void MergeDescriptors(const std::vector<std::string>& paths, const std::string& out_path) {
  std::vector<DescriptorSet> shards;
  std::vector<StoreAttributes> attributes;
  for (const auto& path : paths) {
    shards.push_back(ReadDescriptors(path));
    attributes.push_back(shards.back().attributes);
  }
  const std::vector<Shard> shard_of = CheckShards(paths, attributes);
  DescriptorSet all;
  all.dimension = shards[0].dimension;
  std::vector<int> source;
  for (size_t s = 0; s < shards.size(); ++s) {
    if (shards[s].dimension != all.dimension && shards[s].rows() > 0) throw Error(paths[s] + ": descriptor dimension differs");
    for (size_t row = 0; row < shards[s].rows(); ++row) {  // describe --shard K/N owns candidates i ≡ K-1 (mod N)
      const int64_t candidate = shards[s].candidate[row];
      if (candidate < 0 || !shard_of[s].Owns(static_cast<size_t>(candidate))) {
        throw Error(paths[s] + ": candidate " + std::to_string(candidate) + " does not belong to shard " +
                    shard_of[s].ToString() + " (file renamed, or written by a different sharding)");
      }
    }
    all.Append(shards[s]);
    source.insert(source.end(), shards[s].rows(), static_cast<int>(s));
  }
  // No candidate in two shards.
  std::map<int64_t, int> owner;
  for (size_t row = 0; row < all.rows(); ++row) {
    const auto [it, inserted] = owner.emplace(all.candidate[row], source[row]);
    if (!inserted && it->second != source[row]) {
      throw Error(paths[source[row]] + ": candidate " + std::to_string(all.candidate[row]) + " is also in " + paths[it->second]);
    }
  }
  std::vector<size_t> order(all.rows());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return all.candidate[a] < all.candidate[b]; });
  DescriptorSet merged;
  merged.dimension = all.dimension;
  for (size_t row : order) {
    merged.descriptors.insert(merged.descriptors.end(), all.Row(row), all.Row(row) + all.dimension);
    merged.label.push_back(all.label[row]);
    merged.subject.push_back(all.subject[row]);
    merged.view.push_back(all.view[row]);
    merged.hypothesis_deg.push_back(all.hypothesis_deg[row]);
    merged.true_front.push_back(all.true_front[row]);
    merged.frontal_deg.push_back(all.frontal_deg[row]);
    merged.sample_id.push_back(all.sample_id[row]);
    merged.candidate.push_back(all.candidate[row]);
  }
  merged.attributes = attributes[0];
  merged.attributes["shard"] = "1/1";
  WriteDescriptors(out_path, merged);
}

void MergeCandidates(const std::vector<std::string>& paths, const std::string& out_path) {
  std::vector<CandidateSet> shards;
  std::vector<StoreAttributes> attributes;
  for (const auto& path : paths) {
    shards.push_back(ReadCandidates(path));
    attributes.push_back(shards.back().attributes);
  }
  CheckShards(paths, attributes);
  const std::map<std::string, size_t> session_order = SessionOrder(attributes[0]);
  const auto session_rank = [&](const std::string& session) {
    const auto it = session_order.find(session);
    return it == session_order.end() ? session_order.size() : it->second;  // unknown ones last, by name
  };
  struct Item {
    std::tuple<size_t, std::string, long> key;
    size_t shard, index;
  };
  std::vector<Item> items;
  std::map<std::string, size_t> sample_owner;
  for (size_t s = 0; s < shards.size(); ++s) {
    for (size_t k = 0; k < shards[s].candidates.size(); ++k) {
      const std::string& sample = shards[s].candidates[k].sample_id;
      const auto [it, inserted] = sample_owner.emplace(sample, s);
      if (!inserted && it->second != s) throw Error(paths[s] + ": frame " + sample + " is also in " + paths[it->second]);
      const auto [session, frame] = SessionFrame(sample);
      items.push_back({{session_rank(session), session, frame}, s, k});
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
  CandidateSet merged;
  merged.attributes = attributes[0];
  merged.attributes["shard"] = "1/1";
  for (const Item& item : items) merged.candidates.push_back(std::move(shards[item.shard].candidates[item.index]));
  WriteCandidates(out_path, merged);
}

}  // namespace

void MergeStores(const std::vector<std::string>& shard_paths, const std::string& out_path) {
  if (shard_paths.empty()) throw UsageError("merge: no shard files given");
  const std::string kind = StoreKind(shard_paths[0]);
  for (const auto& path : shard_paths) {
    if (StoreKind(path) != kind) throw Error(path + ": is a '" + StoreKind(path) + "' store, " + shard_paths[0] + " a '" + kind + "' one");
  }
  if (kind == "descriptors") {
    MergeDescriptors(shard_paths, out_path);
  } else if (kind == "candidates") {
    MergeCandidates(shard_paths, out_path);
  } else {
    throw Error(shard_paths[0] + ": cannot merge stores of kind '" + kind + "' (candidates or descriptors)");
  }
}

}  // namespace cylhon
