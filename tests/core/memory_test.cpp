// KeepFreedMemoryForReuse: a frame-sized block (4 MB) comes from the heap, not from a fresh
// mapping, and freeing it keeps it for the next one.
#include "core/memory.h"

#include <gtest/gtest.h>

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cylhon {
namespace {

TEST(Memory, AFrameSizedBlockIsNotMappedAfresh) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator replaces glibc's malloc";
#elif defined(__GLIBC__)
  KeepFreedMemoryForReuse();
  const size_t mapped_before = mallinfo2().hblks;
  void* block = std::malloc(4 << 20);
  ASSERT_NE(block, nullptr);
  EXPECT_EQ(mallinfo2().hblks, mapped_before);  // not an mmap of its own
  std::free(block);
  const size_t kept = mallinfo2().fordblks;  // free bytes the heap keeps
  EXPECT_GE(kept, size_t{4} << 20);          // not trimmed back to the system
#else
  GTEST_SKIP() << "glibc's malloc only";
#endif
}

}  // namespace
}  // namespace cylhon
