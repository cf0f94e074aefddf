// pocketsphinx alignment JSON (storage/word_timings.h).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "storage/word_timings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = zsm_fuzz::write_scratch(".json", data, size);
  try {
    const auto words = zsm::read_pocketsphinx_alignment(path);
    for (std::size_t i = 0; i < words.size(); ++i) {
      if (!std::isfinite(words[i].start) || !std::isfinite(words[i].end)) __builtin_trap();  // times in seconds
      if (!(words[i].end >= words[i].start)) __builtin_trap();            // documented: end >= start
      if (i > 0 && words[i].start < words[i - 1].start) __builtin_trap();  // documented: sorted
    }
  } catch (const zsm::Error&) {
  }
  return 0;
}
