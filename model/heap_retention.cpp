#include "model/heap_retention.h"

#include <malloc.h>

namespace zsm {

bool retain_freed_heap_memory() {
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit systems (half its arena heap size).
  constexpr int kMmapThreshold = 32 << 20;
  constexpr int kTrimThreshold = 1 << 30;
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  return mmap_set && trim_set;
}

}  // namespace zsm
