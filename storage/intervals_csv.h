#pragma once
// cmu_intervals_df.csv (and cmu_intervals_df_transforms.csv): one row per PATS interval.
// Columns are found by header name, so pandas' leading unnamed index column and column order
// do not matter. Times are pandas Timedelta text ("0 days 00:01:23.456000") or plain seconds. An
// interval_id written as a float ("120145.0", pandas' way with a numeric column that has a gap)
// reads as the whole number its file is named by.
#include <optional>
#include <string>
#include <vector>

namespace zsm {

struct IntervalRow {
  std::string interval_id;
  std::string speaker;
  double start_time = 0;  // seconds
  double end_time = 0;    // seconds
  std::string video_link;
  std::string video_fn;
  std::string split;  // dataset column: train, dev or test
  std::size_t line = 0;  // 1-based line in the CSV, for messages
};

struct IntervalsCsv {
  std::vector<IntervalRow> rows;
  // Rows that could not be parsed: "<file>:<line>: <problem>", and each one's line.
  std::vector<std::string> bad_rows;
  std::vector<std::size_t> bad_row_lines;
  // Of those, the ones whose interval_id and speaker did read (a bad dataset or time, a name that
  // is not UTF-8): what they name, so that their file is not also called a file without a row.
  std::vector<IntervalRow> refused_rows;
};

// Throws InputError when the file is missing or lacks a required column.
IntervalsCsv read_intervals_csv(const std::string& path);
void write_intervals_csv(const std::string& path, const std::vector<IntervalRow>& rows);

// "0 days 00:01:23.456000" -> 83.456; "83.456" -> 83.456. nullopt when unparseable.
std::optional<double> parse_timedelta_seconds(const std::string& text);
// 83.456 -> "0 days 00:01:23.456000"
std::string format_timedelta(double seconds);

// Split one CSV line into fields (RFC 4180 quoting).
std::vector<std::string> split_csv_line(const std::string& line);
std::string csv_quote(const std::string& field);

}  // namespace zsm
