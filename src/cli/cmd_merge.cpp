// cylhon merge --out FILE SHARD.h5...: shard stores -> the store a single run writes.
#include "cli/command.h"
#include "core/log.h"
#include "io/merge.h"

namespace cylhon::cli {
namespace {

int RunMerge(const CommandContext& context) {
  const std::string out = RequiredArg(context, "out");
  if (!context.args.count("shards")) throw UsageError("cylhon merge: give the shard files (see --help)");
  const auto shards = context.args["shards"].as<std::vector<std::string>>();
  MergeStores(shards, out);
  spdlog::info("merged {} shards into {}", shards.size(), out);
  return 0;
}

const bool kRegistered = RegisterCommand(
    {"merge", "join shard stores (candidates or descriptors) into one, as a single run writes it",
     "cylhon merge --out FILE SHARD.h5...",
     [](po::options_description& options) {
       options.add_options()("out", po::value<std::string>(), "the merged store")(
           "shards", po::value<std::vector<std::string>>()->multitoken(), "shard stores (positional)");
     },
     {"shards"}, false, RunMerge});

}  // namespace
}  // namespace cylhon::cli
