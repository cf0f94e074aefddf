// cmu_intervals_df.csv (storage/intervals_csv.h), and the Timedelta parser on the same bytes.
// A row the reader accepts has finite times (what the row's start_time and end_time promise).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "storage/intervals_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto seconds = zsm::parse_timedelta_seconds(std::string(reinterpret_cast<const char*>(data), size));
  if (seconds && !std::isfinite(*seconds)) __builtin_trap();
  const std::string& path = zsm_fuzz::write_scratch(".csv", data, size);
  try {
    const zsm::IntervalsCsv csv = zsm::read_intervals_csv(path);
    for (const auto& row : csv.rows)
      if (!std::isfinite(row.start_time) || !std::isfinite(row.end_time)) __builtin_trap();
  } catch (const zsm::Error&) {
  }
  return 0;
}
