// A pairs file (storage/pairs_csv.h), as evaluate, study and synthesize read it, and synthesize's
// rows on top (storage/synthesis_pairs_csv.h). What the readers promise: the source and target
// columns exist, records come in file order with the line they began on, and a synthesize row has a
// source, a style and a finite scale.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "storage/pairs_csv.h"
#include "storage/synthesis_pairs_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = zsm_fuzz::write_scratch(".csv", data, size);
  try {
    const zsm::PairsCsv table = zsm::read_pairs_csv(path);
    if (table.source < 0 || table.target < 0 || table.source == table.target) __builtin_trap();
    std::size_t line = 0;
    for (const auto& record : table.records) {
      if (record.line <= line) __builtin_trap();
      line = record.line;
      (void)table.layout_problem(record);
    }
  } catch (const zsm::Error&) {
  }
  try {
    std::vector<std::string> problems;
    for (const auto& row : zsm::read_synthesis_pairs_csv(path, 1.0, problems))
      if (row.source.empty() || row.style.empty() || !std::isfinite(row.scale)) __builtin_trap();
  } catch (const zsm::Error&) {
  }
  return 0;
}
