#include "storage/csv_record_reader.h"

namespace zsm {

namespace {

// Whether the record is inside a quoted field after `line`, given whether it was when the line
// began: split_csv_line's rule (a quote opens a field only at its start; "" inside is a quote).
bool quoted_after(const std::string& line, bool quoted) {
  bool at_start = !quoted;  // a line that begins outside quotes begins a record
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') continue;
      if (i + 1 < line.size() && line[i + 1] == '"')
        ++i;
      else
        quoted = false;
    } else if (c == '"' && at_start) {
      quoted = true;
      at_start = false;
    } else {
      at_start = c == ',';
    }
  }
  return quoted;
}

}  // namespace

CsvRecordReader::CsvRecordReader(std::istream& in) {
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines_.push_back(std::move(line));
  }
  if (!lines_.empty() && lines_[0].rfind("\xEF\xBB\xBF", 0) == 0) lines_[0].erase(0, 3);
}

bool CsvRecordReader::next(std::string& record) {
  if (at_ >= lines_.size()) return false;
  line_ = at_ + 1;
  record = lines_[at_];
  bool open = quoted_after(record, false);
  std::size_t end = at_ + 1;
  for (; open && end < lines_.size(); ++end) {
    record += '\n';
    record += lines_[end];
    open = quoted_after(lines_[end], true);
  }
  if (open) {  // never closed: this line alone
    record = lines_[at_];
    end = at_ + 1;
  }
  at_ = end;
  return true;
}

}  // namespace zsm
