#include "storage/header_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "storage/intervals_csv.h"

namespace zsm {

std::string CsvRecord::field(int col) const {
  return col >= 0 && static_cast<std::size_t>(col) < fields.size() ? fields[static_cast<std::size_t>(col)] : std::string();
}

int HeaderCsv::column(std::initializer_list<const char*> names) const {
  for (const char* n : names)
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == n) return static_cast<int>(i);
  return -1;
}

HeaderCsv read_header_csv(const std::string& path, const std::string& unreadable, const std::string& empty) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, unreadable);
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, empty);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  HeaderCsv csv;
  csv.header = split_csv_line(line);
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    csv.records.push_back({number, split_csv_line(line)});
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
