#include "storage/intervals_csv.h"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/text_case.h"
#include "storage/csv_record_reader.h"

namespace zsm {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, at_start = true;  // at_start: nothing of this field read yet
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"' && at_start) {  // a quote opens a field only at its start (RFC 4180, Python's csv)
      quoted = true;
      at_start = false;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
      at_start = true;
    } else if (c != '\r') {
      field += c;
      at_start = false;
    }
  }
  fields.push_back(std::move(field));
  return fields;
}

std::string csv_quote(const std::string& field) {
  if (field.find_first_of(",\"\n") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::optional<double> parse_timedelta_seconds(const std::string& text) {
  if (text.empty()) return std::nullopt;
  long days = 0;
  int h = 0, m = 0;
  double s = 0;
  int consumed = 0;
  // %lf also reads "inf" and "nan" (and huge exponents): such a time is no time.
  const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  if (std::sscanf(text.c_str(), "%ld days %d:%d:%lf%n", &days, &h, &m, &s, &consumed) == 4 &&
      static_cast<std::size_t>(consumed) == text.size())
    return finite(static_cast<double>(days) * 86400.0 + h * 3600.0 + m * 60.0 + s);
  if (std::sscanf(text.c_str(), "%d:%d:%lf%n", &h, &m, &s, &consumed) == 3 &&
      static_cast<std::size_t>(consumed) == text.size())
    return finite(h * 3600.0 + m * 60.0 + s);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != nullptr && *end == '\0' && std::isfinite(v)) return v;
  return std::nullopt;
}

std::string format_timedelta(double seconds) {
  const long total_us = std::lround(seconds * 1e6);
  const long days = total_us / 86400000000L;
  long rest = total_us % 86400000000L;
  const long h = rest / 3600000000L;
  rest %= 3600000000L;
  const long m = rest / 60000000L;
  rest %= 60000000L;
  const long s = rest / 1000000L;
  const long us = rest % 1000000L;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%ld days %02ld:%02ld:%02ld.%06ld", days, h, m, s, us);
  return buf;
}

IntervalsCsv read_intervals_csv(const std::string& path) {
  refuse_folder_as_csv(path);
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be opened (is this a PATS data folder?)");
  CsvRecordReader records(in);
  std::string line;
  if (!records.next(line)) throw InputError(path, "is empty; expected a header row");
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[trim_whitespace(header[i])] = i;
  for (const char* required : {"interval_id", "speaker", "start_time", "end_time", "dataset"})
    if (!col.count(required)) throw InputError(path, std::string("has no column '") + required + "'");
  const auto get = [&](const std::vector<std::string>& f, const char* name) -> std::string {
    auto it = col.find(name);
    return it != col.end() && it->second < f.size() ? f[it->second] : std::string();
  };
  IntervalsCsv out;
  while (records.next(line)) {
    const std::size_t line_no = records.line();
    if (line.empty()) continue;
    const auto f = split_csv_line(line);
    // A row of empty fields (",,,,": a spreadsheet's leftover row) is a blank line.
    if (std::all_of(f.begin(), f.end(), [](const std::string& x) { return trim_whitespace(x).empty(); })) continue;
    const auto where = path + ":" + std::to_string(line_no) + ": ";
    if (f.size() < header.size()) {
      out.bad_row_lines.push_back(line_no);
      out.bad_rows.push_back(where + "has " + std::to_string(f.size()) + " fields, the header has " +
                             std::to_string(header.size()));
      continue;
    }
    IntervalRow row;
    row.line = line_no;
    row.interval_id = whole_number_id(trim_whitespace(get(f, "interval_id")));
    // Spaces around a field (a CSV written with ", " between fields) are no part of a name.
    row.speaker = trim_whitespace(get(f, "speaker"));
    row.video_link = trim_whitespace(get(f, "video_link"));
    row.video_fn = trim_whitespace(get(f, "video_fn"));
    row.split = to_lower_ascii(trim_whitespace(get(f, "dataset")));
    const auto start = parse_timedelta_seconds(trim_whitespace(get(f, "start_time")));
    const auto end = parse_timedelta_seconds(trim_whitespace(get(f, "end_time")));
    if (row.interval_id.empty() || row.speaker.empty()) {
      out.bad_row_lines.push_back(line_no);
      out.bad_rows.push_back(where + "empty interval_id or speaker");
      continue;
    }
    const auto refuse = [&](const std::string& problem) {
      out.bad_row_lines.push_back(line_no);
      out.bad_rows.push_back(where + problem);
      out.refused_rows.push_back(row);
    };
    if (!is_utf8(row.interval_id) || !is_utf8(row.speaker)) {  // names go into checkpoints, banks and JSON
      refuse("interval_id or speaker is not UTF-8 text (save the CSV as UTF-8)");
      continue;
    }
    if (row.split != "train" && row.split != "dev" && row.split != "test") {
      refuse("dataset '" + get(f, "dataset") + "' is not train, dev or test");
      continue;
    }
    if (!start || !end) {
      refuse("start_time or end_time is not a time ('" + get(f, "start_time") + "', '" + get(f, "end_time") + "')");
      continue;
    }
    row.start_time = *start;
    row.end_time = *end;
    out.rows.push_back(std::move(row));
  }
  return out;
}

void write_intervals_csv(const std::string& path, const std::vector<IntervalRow>& rows) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(path, "cannot be written");
    out << "interval_id,speaker,start_time,end_time,delta_time,video_link,video_fn,dataset\n";
    for (const auto& r : rows) {
      out << csv_quote(r.interval_id) << ',' << csv_quote(r.speaker) << ',' << format_timedelta(r.start_time) << ','
          << format_timedelta(r.end_time) << ',' << format_timedelta(r.end_time - r.start_time) << ','
          << csv_quote(r.video_link) << ',' << csv_quote(r.video_fn) << ',' << r.split << '\n';
    }
    if (!out) throw InputError(path, "write failed");
  }
  std::rename(tmp.c_str(), path.c_str());
}

}  // namespace zsm
