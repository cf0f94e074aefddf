// cmu_intervals_df.csv (storage/intervals_csv.h), and the Timedelta parser on the same bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "storage/intervals_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)zsm::parse_timedelta_seconds(std::string(reinterpret_cast<const char*>(data), size));
  const std::string& path = zsm_fuzz::write_scratch(".csv", data, size);
  try {
    (void)zsm::read_intervals_csv(path);
  } catch (const zsm::Error&) {
  }
  return 0;
}
