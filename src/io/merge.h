// Joining the shard outputs of a batch stage (`--shard K/N`) into the store a single run writes.
#pragma once

#include <string>
#include <vector>

#include "io/stores.h"

namespace cylhon {

/// \brief Merges shard stores of one kind (candidates or descriptors) into `out_path`. Checks that
/// every shard has the same attributes (options, config, source) apart from `shard`, that the shards
/// are 1/N ... N/N exactly once each (naming the missing ones), that no item appears in two shards,
/// and that every descriptor row's candidate i belongs to its shard (i mod N = K-1). Rows come out in
/// the order a single run writes them (descriptors by candidate index; candidates by session, in the
/// source recording's recording.ini order when it is readable, else by name, then frame), with
/// shard = K/N replaced by "1/1", so the result equals a single run's store byte for byte. The output
/// is written atomically (a temporary name, then rename).
void MergeStores(const std::vector<std::string>& shard_paths, const std::string& out_path);

}  // namespace cylhon
