#pragma once
// The style bank's vectors as unit rows for exact cosine scans (`style query --segments`): mapped
// from the bank's rows file (storage/style_bank_rows_file.h) when it matches the bank, otherwise
// read from the bank in one pass over its blobs and normalised, and the rows file rewritten so the
// next scan maps it. The writers (`style build`, `style add`, `style remove`) refresh the file after
// their last transaction, so queries of a bank this program wrote map it at once.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "core/array2d.h"
#include "storage/style_bank.h"
#include "storage/style_bank_rows_file.h"

namespace zsm {

class StyleBankRows {
 public:
  // `rewrite_stale`: rewrite a missing or stale rows file (a failure to write it is a warning).
  static StyleBankRows load(const StyleBank& bank, bool rewrite_stale = true);
  // Rewrites the bank's rows file unless it already matches the bank (the writers' last step);
  // false (after a warning naming the file) when it cannot be written.
  static bool refresh(const StyleBank& bank);

  std::size_t rows() const;
  std::size_t cols() const;
  const float* unit_rows() const;             // rows() x cols(), row-major, each of length 1 (or 0)
  std::int64_t vector_id(std::size_t row) const;
  bool mapped() const { return mapped_.has_value(); }  // from the rows file (else read from SQLite)

 private:
  std::optional<MappedStyleBankRows> mapped_;
  StyleBankMatrix read_;  // when not mapped
};

}  // namespace zsm
