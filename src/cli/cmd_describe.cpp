// cylhon describe --candidates FILE --out descriptors.h5: the cylindrical HON descriptor of every
// candidate (paper §2.2, eq. 5-8), one row per (candidate, view, hypothesis) plus the true-front
// rows of the humans (DESIGN §4.4), and with [scan_negatives] per_human > 0 the off-centre
// cylinders on people as object rows (descriptor/scan_negatives.h). Shardable: shard K/N describes
// the candidates i it owns. Owns [descriptor] and [scan_negatives].
// --baseline esf|vfh describes the complete point clouds with PCL's ESF or VFH instead (Table 2's
// global-descriptor baselines, baselines/global_descriptors.h): the same rows and store, so train
// and evaluate take them as they are (what `cylhon sweep` methods esf and vfh run).
#include <chrono>
#include <cstdio>

#include "baselines/global_descriptors.h"
#include "cli/command.h"
#include "core/log.h"
#include "descriptor/describe.h"
#include "descriptor/scan_negatives.h"
#include "io/stores.h"

namespace cylhon::cli {
namespace {

// The store's provenance: the effective config, the input, the candidates' own attributes.
void AddProvenance(const CommandContext& context, const CandidateSet& candidates,
                   const std::string& candidates_path, const std::string& inputs_hash,
                   DescriptorSet* set) {
  set->attributes["config"] = context.config_text;
  set->attributes["source_candidates"] = candidates_path;
  set->attributes["shard"] = context.shard.ToString();
  set->attributes["inputs_hash"] = inputs_hash;
  for (const auto& [key, value] : candidates.attributes) {
    if (key != "cylhon_store") set->attributes["candidates." + key] = value;
  }
}

// --baseline esf|vfh: one global descriptor per complete point cloud (DescribeGlobal's rows).
int DescribeBaseline(const CommandContext& context, const std::string& baseline,
                     const std::string& candidates_path, const std::string& out_path) {
  GlobalDescriptorKind kind;
  if (baseline == "esf") {
    kind = GlobalDescriptorKind::kEsf;
  } else if (baseline == "vfh") {
    kind = GlobalDescriptorKind::kVfh;
  } else {
    throw UsageError("cylhon describe: --baseline '" + baseline + "' is not one of esf, vfh");
  }
  if (!context.shard.IsWhole())
    throw UsageError("cylhon describe: --baseline does not shard (drop --shard " +
                     context.shard.ToString() + ")");
  if (ScanNegativesBinding().Parse(context.config).per_human > 0)
    throw UsageError("cylhon describe: --baseline: [scan_negatives] per_human is for the "
                     "cylindrical descriptor only (set it to 0)");
  // The baseline is part of what the store is made from.
  const std::string inputs_hash = InputsHash(context, {candidates_path}) + "+" + baseline;
  if (OutputUpToDate(context, out_path, inputs_hash)) return 0;
  const CandidateSet candidates = ReadCandidates(candidates_path);
  const std::string name = GlobalDescriptorName(kind);
  spdlog::info("describe: {} of {} candidates from {}, D = {}", name, candidates.candidates.size(),
               candidates_path, GlobalDescriptorDimension(kind));
  const auto start = std::chrono::steady_clock::now();
  DescriptorSet set =
      DescribeGlobal(candidates, kind, static_cast<uint64_t>(context.run.seed));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  AddProvenance(context, candidates, candidates_path, inputs_hash, &set);
  WriteDescriptors(out_path, set);
  std::printf("%lld %s rows of dimension %d (%.1f s) -> %s\n", static_cast<long long>(set.rows()),
              name.c_str(), set.dimension, seconds, out_path.c_str());
  return 0;
}

int RunDescribe(const CommandContext& context) {
  const std::string candidates_path = RequiredArg(context, "candidates");
  const std::string out_path = RequiredArg(context, "out");
  if (context.args.count("baseline"))
    return DescribeBaseline(context, context.args["baseline"].as<std::string>(), candidates_path,
                            out_path);
  const DescriptorOptions options = DescriptorOptionsBinding().Parse(context.config);
  const ScanNegativeOptions negatives = ScanNegativesBinding().Parse(context.config);
  const std::string inputs_hash = InputsHash(context, {candidates_path});
  if (OutputUpToDate(context, out_path, inputs_hash)) return 0;
  const CandidateSet candidates = ReadCandidates(candidates_path);
  spdlog::info("describe: {} candidates from {} (shard {}), D = {}", candidates.candidates.size(),
               candidates_path, context.shard.ToString(), options.dimension());

  const auto start = std::chrono::steady_clock::now();
  DescribeStats stats;
  const Shard shard = context.shard;
  DescriptorSet set = DescribeCandidates(
      candidates, options, [shard](size_t i) { return shard.Owns(i); }, &stats, candidates_path);
  int64_t shifts = 0;
  if (negatives.per_human > 0) {
    const DescriptorSet shifted = DescribeScanNegatives(
        candidates, options, negatives, [shard](size_t i) { return shard.Owns(i); }, &shifts);
    set.Append(shifted);
    spdlog::info("describe: [scan_negatives] {} off-centre cylinders on people -> {} object rows",
                 shifts, shifted.rows());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Provenance: the descriptor options (from DescribeCandidates), the effective config, the input.
  AddProvenance(context, candidates, candidates_path, inputs_hash, &set);
  WriteDescriptors(out_path, set);

  spdlog::info("describe: {}", stats.Summary());
  if (stats.skipped_too_few > 0) {
    spdlog::warn(
        "describe: {} candidates skipped with fewer than {} valid points inside the cylinder",
        stats.skipped_too_few, options.min_points);
  }
  if (stats.humans_without_front > 0) {
    spdlog::warn("describe: {} humans have no frontal_deg: no true-front row for them",
                 stats.humans_without_front);
  }
  std::printf(
      "%lld rows of dimension %d from %lld of %lld candidates (%.1f ms per candidate) -> %s\n",
      static_cast<long long>(set.rows()), set.dimension, static_cast<long long>(stats.described),
      static_cast<long long>(stats.candidates),
      stats.described > 0 ? 1000.0 * seconds / double(stats.described) : 0.0, out_path.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"describe",
                     "candidates.h5 -> cylindrical HON descriptors (descriptors.h5)",
                     "cylhon describe --candidates FILE --out descriptors.h5 [--shard K/N]\n"
                     "cylhon describe --candidates FILE --out descriptors.h5 --baseline esf|vfh",
                     [](po::options_description& options) {
                       options.add_options()("candidates", po::value<std::string>(),
                                             "candidates.h5 written by cylhon reconstruct")(
                           "out", po::value<std::string>(), "the descriptors.h5 to write")(
                           "baseline", po::value<std::string>(),
                           "esf or vfh: PCL's global descriptor of each complete point cloud "
                           "instead of the cylindrical one (Table 2's baselines; [descriptor] "
                           "is not used)");
                     },
                     {},
                     true,
                     RunDescribe}) &&
    RegisterSection(DescriptorOptionsBinding().spec()) &&
    RegisterSection(ScanNegativesBinding().spec());

}  // namespace
}  // namespace cylhon::cli
