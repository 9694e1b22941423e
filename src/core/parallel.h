// Work items run on several threads whose results do not depend on the thread count: each item
// writes only its own slot, and the error an item throws is rethrown for the lowest such item.
//
//   std::vector<Result> results(items.size());
//   ParallelFor(items.size(), threads, [&](size_t i) { results[i] = Work(items[i]); });
#pragma once

#include <cstddef>
#include <functional>

namespace cylhon {

/// \brief body(0) ... body(count - 1) on min(threads, count) threads (the caller's among them).
/// When items throw, the others still started finish, no new ones start, and the exception of the
/// lowest failed index is rethrown.
void ParallelFor(size_t count, int threads, const std::function<void(size_t)>& body);

}  // namespace cylhon
