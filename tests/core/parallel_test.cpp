// ParallelFor: every item once, results independent of the thread count, the lowest error rethrown.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace cylhon {
namespace {

TEST(ParallelFor, EveryItemRunsOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> runs(100, 0);
    ParallelFor(runs.size(), threads, [&](size_t i) { runs[i] += static_cast<int>(i) + 1; });
    for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], static_cast<int>(i) + 1) << threads;
  }
  ParallelFor(0, 4, [](size_t) { FAIL() << "no item to run"; });
}

TEST(ParallelFor, TheLowestFailingItemsErrorIsRethrown) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> started{0};
    try {
      ParallelFor(1000, threads, [&](size_t i) {
        ++started;
        if (i == 7 || i == 9) throw std::runtime_error("item " + std::to_string(i));
      });
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "item 7") << threads;
    }
    EXPECT_LT(started.load(), 1000) << "items kept starting after a failure";
  }
}

}  // namespace
}  // namespace cylhon
