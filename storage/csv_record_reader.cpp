#include "storage/csv_record_reader.h"

#include <cstdint>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "core/error.h"

namespace zsm {

void refuse_folder_as_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a CSV file");
}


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

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// UTF-16 text after its byte-order mark (little- or big-endian) as UTF-8; an unpaired surrogate
// or a last odd byte becomes U+FFFD.
std::string utf16_to_utf8(const std::string& bytes, bool little_endian) {
  std::string out;
  out.reserve(bytes.size() / 2);
  const auto unit = [&](std::size_t i) -> std::uint32_t {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    return little_endian ? (a | (b << 8)) : ((a << 8) | b);
  };
  std::size_t i = 2;
  for (; i + 1 < bytes.size(); i += 2) {
    const std::uint32_t u = unit(i);
    if (u >= 0xD800 && u < 0xDC00 && i + 3 < bytes.size() && unit(i + 2) >= 0xDC00 && unit(i + 2) < 0xE000) {
      append_utf8(out, 0x10000 + ((u - 0xD800) << 10) + (unit(i + 2) - 0xDC00));
      i += 2;
    } else {
      append_utf8(out, u >= 0xD800 && u < 0xE000 ? 0xFFFD : u);
    }
  }
  if (i < bytes.size()) append_utf8(out, 0xFFFD);
  return out;
}

}  // namespace

CsvRecordReader::CsvRecordReader(std::istream& in) {
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // Spreadsheets save "Unicode text" as UTF-16 with a byte-order mark (Python's encode('utf-16')
  // too): read as the UTF-8 it stands for. A UTF-8 byte-order mark is dropped.
  if (text.rfind("\xFF\xFE", 0) == 0) text = utf16_to_utf8(text, true);
  else if (text.rfind("\xFE\xFF", 0) == 0) text = utf16_to_utf8(text, false);
  else if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  // Lines end in LF, CRLF, or a lone CR (classic Mac OS, Excel's "CSV (Macintosh)").
  std::string line;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '\n' && c != '\r') {
      line += c;
      continue;
    }
    if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    lines_.push_back(std::move(line));
    line.clear();
  }
  if (!line.empty()) lines_.push_back(std::move(line));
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
