#include "pipeline/style_bank_rows.h"

#include "core/error.h"
#include "core/log.h"
#include "core/text_case.h"
#include "eval/cosine_top_k.h"

namespace zsm {

namespace {

bool write_rows_file(const StyleBank& bank, const StyleBankMatrix& unit) {
  if (unit.stamp.empty()) return false;  // a bank from before bank ids: nothing to name the file with
  const std::string path = style_bank_rows_file_path(bank.path());
  try {
    write_style_bank_rows_file(path, unit.stamp, unit.values, unit.vector_ids);
    log_debug("style bank: rows file " + path + " written (" + counted(unit.values.rows, "vector") + ")");
    return true;
  } catch (const Error& e) {
    log_warn(std::string(e.what()) + " (queries over segments read the bank itself instead; slower on large banks)");
    return false;
  }
}

}  // namespace

StyleBankRows StyleBankRows::load(const StyleBank& bank, bool rewrite_stale) {
  StyleBankRows out;
  const std::string stamp = bank.content_stamp();
  const std::string path = style_bank_rows_file_path(bank.path());
  std::string why_not = "the bank has no id yet";
  if (!stamp.empty()) out.mapped_ = MappedStyleBankRows::open(path, stamp, bank.style_dim(), &why_not);
  if (out.mapped_) return out;
  log_debug("style bank: rows file " + path + " not used (" + why_not + "); reading the vectors from the bank");
  out.read_ = bank.matrix();
  normalize_rows(out.read_.values);
  if (rewrite_stale) write_rows_file(bank, out.read_);
  return out;
}

bool StyleBankRows::refresh(const StyleBank& bank) {
  const std::string stamp = bank.content_stamp();
  if (stamp.empty()) return false;
  if (MappedStyleBankRows::open(style_bank_rows_file_path(bank.path()), stamp, bank.style_dim())) return true;
  StyleBankMatrix m = bank.matrix();
  normalize_rows(m.values);
  return write_rows_file(bank, m);
}

std::size_t StyleBankRows::rows() const { return mapped_ ? mapped_->rows() : read_.values.rows; }
std::size_t StyleBankRows::cols() const { return mapped_ ? mapped_->cols() : read_.values.cols; }
const float* StyleBankRows::unit_rows() const { return mapped_ ? mapped_->unit_rows() : read_.values.values.data(); }
std::int64_t StyleBankRows::vector_id(std::size_t row) const {
  return mapped_ ? mapped_->vector_ids()[row] : read_.vector_ids.at(row);
}

}  // namespace zsm
