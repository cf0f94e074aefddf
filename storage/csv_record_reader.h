#pragma once
// A CSV file read record by record, for split_csv_line. A record is one line, or several when a
// quoted field spans line breaks (RFC 4180; pandas writes such fields). As in split_csv_line (and
// Python's csv module), a quote opens a field only at the field's start: 5" in the middle of a
// field, or a # comment, is text. A UTF-8 byte-order mark at the start (Excel, pandas'
// "utf-8-sig") is dropped, UTF-16 with a byte-order mark (a spreadsheet's "Unicode text", Python's
// encode('utf-16')) is read as the UTF-8 it stands for, and lines end in LF, CRLF or a lone CR (Excel's
// "CSV (Macintosh)"); a line break inside a quoted field, whichever of the three, reads as '\n'. A quoted field never closed before the end
// of the file ends its record at its own line, so that it costs that row, not every row after it.
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace zsm {

// Throws InputError(path, "is a folder, not a CSV file") for a folder, which an ifstream opens
// and then fails to read with an exception that names no file.
void refuse_folder_as_csv(const std::string& path);

class CsvRecordReader {
 public:
  explicit CsvRecordReader(std::istream& in);  // reads the whole stream
  // The next record (line breaks inside quotes kept as '\n'); false after the last one.
  bool next(std::string& record);
  // The 1-based line on which the last record began, for messages.
  std::size_t line() const { return line_; }

 private:
  std::vector<std::string> lines_;
  std::size_t at_ = 0, line_ = 0;
};

}  // namespace zsm
