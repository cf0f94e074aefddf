#include "storage/header_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "core/text_case.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"

namespace zsm {

std::string CsvRecord::field(int col) const {
  return col >= 0 && static_cast<std::size_t>(col) < fields.size() ? fields[static_cast<std::size_t>(col)] : std::string();
}

int HeaderCsv::column(std::initializer_list<const char*> names) const {
  for (const char* n : names) {
    const std::string wanted = to_lower_ascii(n);
    for (std::size_t i = 0; i < header.size(); ++i)
      if (to_lower_ascii(header[i]) == wanted) return static_cast<int>(i);
  }
  return -1;
}

HeaderCsv read_header_csv(const std::string& path, const std::string& unreadable, const std::string& empty) {
  refuse_folder_as_csv(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, unreadable);
  CsvRecordReader records(in);
  std::string line;
  if (!records.next(line)) throw InputError(path, empty);
  HeaderCsv csv;
  csv.header = split_csv_line(line);
  for (auto& name : csv.header) name = trim_whitespace(name);
  while (records.next(line)) {
    if (line.empty()) continue;
    CsvRecord record{records.line(), split_csv_line(line)};
    // A row of empty fields (",,,,": what a spreadsheet saves for rows it once had) is a blank line.
    if (std::all_of(record.fields.begin(), record.fields.end(), [](const std::string& f) { return trim_whitespace(f).empty(); }))
      continue;
    csv.records.push_back(std::move(record));
  }
  return csv;
}

std::optional<double> parse_finite_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == nullptr || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace zsm
