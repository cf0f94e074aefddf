#pragma once
// A pairs file as a table, read the same way by evaluate's PAIRS.csv (eval/evaluation_pairs_csv.h),
// a study's --pairs (study/study_pairs.h) and synthesize --pairs (storage/synthesis_pairs_csv.h), so
// that a file one of them reads, the others read too. Blank lines, rows of empty fields (",,,") and lines starting with '#' are
// skipped (but not "#42...", a bank vector as a style). A first row that names one of the pair columns (storage/pair_columns.h: source_interval,
// target_speaker, reference_interval, condition, style_scale, or their other names) is the header,
// and the columns are found by name. Without one, the columns are
// source_interval,target_speaker[,condition] (the layout evaluate has always read); a row with more
// fields then needs a header to say what they are, and a line of the log says the file was read
// without one (a header naming none of the columns, such as src,speaker, reads as the first pair).
#include <cstddef>
#include <string>
#include <vector>

#include "storage/header_csv.h"

namespace zsm {

struct PairsCsv {
  bool has_header = false;
  // Column indexes; -1 when the file has no such column.
  int source = 0, target = 1, reference = -1, condition = 2, scale = -1;
  std::vector<CsvRecord> records;  // the rows after any header, fields trimmed, in file order

  std::size_t header_fields = 0;  // fields of the header row (0 without one)

  // Why `record` is no pair whatever the command: a row of more than three fields without a
  // header, or a row with a non-empty field past the header's last column (what an unquoted comma
  // inside a field makes): columns nothing names. Empty fields past it (a trailing comma) are no
  // problem. Empty when there is no such problem.
  std::string layout_problem(const CsvRecord& record) const;

  // Why `record` names no pair: its source interval or its target missing or empty, in one wording
  // for every command ("needs a source interval and a target speaker: the target speaker is
  // empty"). `target_name` is what the command calls the target: "target speaker", "style".
  // Empty when both are there.
  std::string missing_pair_problem(const CsvRecord& record, const std::string& target_name) const;
};

// Throws InputError naming the file when it cannot be read, holds no row, is one field split by
// tabs or semicolons, or has a header that names a column twice, lacks a source or a target
// column, or is followed by no row.
PairsCsv read_pairs_csv(const std::string& path);

}  // namespace zsm
