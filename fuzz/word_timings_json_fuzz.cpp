// pocketsphinx alignment JSON (storage/word_timings.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "storage/word_timings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = zsm_fuzz::write_scratch(".json", data, size);
  try {
    zsm_fuzz::check_word_timings(zsm::read_pocketsphinx_alignment(path));
  } catch (const zsm::Error&) {
  }
  return 0;
}
