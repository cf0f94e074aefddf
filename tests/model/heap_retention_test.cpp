#include "model/heap_retention.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>

namespace zsm {
namespace {

// A 16 MiB block is served from the heap, not by its own mmap, and once freed it stays in the heap
// as free memory, where the next block of that size is found without asking the system again.
TEST(HeapRetention, LargeBlocksComeFromTheHeapAndStayThereWhenFreed) {
  ASSERT_TRUE(retain_freed_heap_memory());
  constexpr std::size_t kBytes = 16u << 20;
  const struct mallinfo2 before = mallinfo2();
  void* block = std::malloc(kBytes);
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);
  const struct mallinfo2 allocated = mallinfo2();
  EXPECT_EQ(allocated.hblks, before.hblks) << "the block was mmapped";
  std::free(block);
  const struct mallinfo2 freed = mallinfo2();
  EXPECT_GE(freed.fordblks, kBytes) << "the freed block went back to the system";
  EXPECT_EQ(freed.arena, allocated.arena) << "the heap was trimmed";
}

}  // namespace
}  // namespace zsm
