#pragma once
// The style bank's vectors as unit rows in one contiguous file beside the bank (BANK.matrix), so
// that an exact cosine scan over a million vectors maps one file instead of reading a million
// blobs out of SQLite. A derived cache: always written whole (a temporary file renamed over the
// old one), stamped with the bank's content stamp (StyleBank::content_stamp), and used only when
// that stamp is the bank's current one and the file's sizes are whole; deleting it is always safe.
//
// Layout, little-endian, fixed 64-byte header:
//   char magic[8] "ZSMROWS1" | u64 rows | u64 cols | u64 stamp_bytes | u64 ids_offset |
//   u64 values_offset | u64 file_bytes | u64 reserved (0)
// then the stamp's text at byte 64, the rows' bank vector ids (int64[rows]) at ids_offset
// (8-aligned), and the unit rows (float32[rows * cols], row-major) at values_offset (64-aligned).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// BANK + ".matrix".
std::string style_bank_rows_file_path(const std::string& bank_path);

// Writes the file at `path` (through `path`.tmp.PID, renamed over it). Throws zsm::Error naming
// the file when it cannot be written; the previous file, if any, is left as it was.
void write_style_bank_rows_file(const std::string& path, const std::string& stamp, const Array2D<float>& unit_rows,
                                const std::vector<std::int64_t>& vector_ids);

// A read-only memory map of a rows file.
class MappedStyleBankRows {
 public:
  // The file mapped, when it exists, is whole, and carries `stamp` with `cols` columns; nullopt
  // otherwise, with the reason in `why_not` (missing, another stamp, truncated...).
  static std::optional<MappedStyleBankRows> open(const std::string& path, const std::string& stamp, std::size_t cols,
                                                 std::string* why_not = nullptr);
  MappedStyleBankRows(MappedStyleBankRows&&) noexcept;
  MappedStyleBankRows& operator=(MappedStyleBankRows&&) noexcept;
  MappedStyleBankRows(const MappedStyleBankRows&) = delete;
  MappedStyleBankRows& operator=(const MappedStyleBankRows&) = delete;
  ~MappedStyleBankRows();

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  const float* unit_rows() const { return values_; }
  const std::int64_t* vector_ids() const { return ids_; }

 private:
  MappedStyleBankRows() = default;
  void* map_ = nullptr;
  std::size_t map_bytes_ = 0;
  std::size_t rows_ = 0, cols_ = 0;
  const float* values_ = nullptr;
  const std::int64_t* ids_ = nullptr;
};

}  // namespace zsm
