#pragma once
// A CSV file with a header line, read whole (storage/csv_record_reader.h: byte-order mark, CRLF and
// quoted line breaks handled): the header's names, trimmed, and every non-empty record after it
// (fields split with split_csv_line), each with its line number for messages. What the manifests
// and the study key are read with (pairs files: storage/pairs_csv.h).
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace zsm {

struct CsvRecord {
  std::size_t line = 0;  // 1-based line number in the file
  std::vector<std::string> fields;
  // The field in column `col`; empty when col < 0 or the line is shorter.
  std::string field(int col) const;
};

struct HeaderCsv {
  std::vector<std::string> header;
  std::vector<CsvRecord> records;
  // The column of the first of `names` the header has, in any case (a survey tool's "Participant"
  // is participant); -1 when none.
  int column(std::initializer_list<const char*> names) const;
};

// InputError(path, unreadable) when the file cannot be opened, InputError(path, empty) when it has
// no header line.
HeaderCsv read_header_csv(const std::string& path, const std::string& unreadable, const std::string& empty);

// A CSV field as a finite number: the whole text must be one (strtod), else nullopt.
std::optional<double> parse_finite_double(const std::string& text);

}  // namespace zsm
