// NumPy .npy (media/npy.h): both readers on each input. An array read has as many values as its
// shape says.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "media/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = zsm_fuzz::write_scratch(".npy", data, size);
  try {
    const auto a = zsm::read_npy_float32(path);
    if (a.values.size() != a.rows * a.cols) __builtin_trap();
  } catch (const zsm::Error&) {
  }
  try {
    (void)zsm::read_npy_int64(path);
  } catch (const zsm::Error&) {
  }
  return 0;
}
