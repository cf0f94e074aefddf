#include "storage/pairs_csv.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <span>
#include <string_view>

#include "core/error.h"
#include "core/log.h"
#include "core/text_case.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"
#include "storage/pair_columns.h"

namespace zsm {
namespace {

constexpr const char* kLayout = "a header naming the source_interval and target_speaker columns, or rows "
                                "source_interval,target_speaker[,condition]";

// A line starting with '#' is a comment, but "#42" (a '#' and a digit) is a bank vector, a style
// synthesize takes, in a file whose first column is the style.
bool is_comment(const std::string& trimmed) {
  return trimmed[0] == '#' && !(trimmed.size() > 1 && std::isdigit(static_cast<unsigned char>(trimmed[1])));
}

bool names_a_pair_column(const std::vector<std::string>& fields) {
  for (const std::span<const std::string_view> names :
       {std::span<const std::string_view>(kPairSourceColumns), std::span<const std::string_view>(kPairTargetColumns),
        std::span<const std::string_view>(kPairReferenceColumns), std::span<const std::string_view>(kPairConditionColumns),
        std::span<const std::string_view>(kPairScaleColumns)})
    if (find_pair_column(fields, names) >= 0) return true;
  return false;
}

}  // namespace

std::string PairsCsv::layout_problem(const CsvRecord& record) const {
  if (has_header) {
    for (std::size_t i = header_fields; i < record.fields.size(); ++i)
      if (!record.fields[i].empty())
        return "has " + std::to_string(record.fields.size()) + " fields and the header names " + std::to_string(header_fields) +
               " columns (field " + std::to_string(i + 1) + " is \"" + record.fields[i] +
               "\"); a comma inside a field needs the field in double quotes";
    return "";
  }
  // Empty fields at the end (a spreadsheet's trailing commas) carry nothing.
  std::size_t used = record.fields.size();
  while (used > 0 && record.fields[used - 1].empty()) --used;
  if (used <= 3) return "";
  return "has " + std::to_string(used) +
         " fields; without a header row a pairs file has source_interval,target_speaker[,condition] (add a header row to carry "
         "other columns)";
}

std::string PairsCsv::missing_pair_problem(const CsvRecord& record, const std::string& target_name) const {
  // "missing" past the row's last field, "empty" for a field that is there.
  const auto state = [&](int col, bool empty) -> std::string {
    if (!empty) return "";
    return col >= 0 && static_cast<std::size_t>(col) < record.fields.size() ? "empty" : "missing";
  };
  const std::string s = state(source, pair_interval_id(record.field(source)).empty());
  const std::string t = state(target, record.field(target).empty());
  if (s.empty() && t.empty()) return "";
  std::string what = !s.empty() && s == t  ? "both are " + s
                     : !s.empty() && !t.empty() ? "the source interval is " + s + " and the " + target_name + " " + t
                     : !s.empty()               ? "the source interval is " + s
                                                : "the " + target_name + " is " + t;
  if (s == "missing" || t == "missing")
    what += " (the row has " + std::to_string(record.fields.size()) + " field" + (record.fields.size() == 1 ? "" : "s") + ")";
  return "needs a source interval and a " + target_name + ": " + what;
}

PairsCsv read_pairs_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder: give the pairs file (a CSV)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot read the pairs file (expected ") + kLayout + ")");
  PairsCsv out;
  CsvRecordReader records(in);
  std::string line;
  bool first = true;
  while (records.next(line)) {
    const std::string trimmed = trim_whitespace(line);
    if (trimmed.empty() || is_comment(trimmed)) continue;
    CsvRecord record{records.line(), split_csv_line(line)};
    for (auto& f : record.fields) f = trim_whitespace(f);
    // A row of empty fields (",,,": what a spreadsheet saves for rows it once had) is a blank line.
    if (std::all_of(record.fields.begin(), record.fields.end(), [](const std::string& f) { return f.empty(); })) continue;
    const std::string where = "line " + std::to_string(record.line);
    if (first) {
      first = false;
      if (const std::string hint = separator_hint(record.fields); !hint.empty()) throw InputError(path, where + " is one field" + hint);
      // A first row that names a column is the header (a row of ids would have to call an interval
      // "source" or a speaker "target_speaker").
      if (names_a_pair_column(record.fields)) {
        out.has_header = true;
        out.header_fields = record.fields.size();
        if (const std::string repeated = repeated_pair_column(record.fields); !repeated.empty())
          throw InputError(path, where + ": " + repeated);
        out.source = find_pair_column(record.fields, kPairSourceColumns);
        out.target = find_pair_column(record.fields, kPairTargetColumns);
        out.reference = find_pair_column(record.fields, kPairReferenceColumns);
        out.condition = find_pair_column(record.fields, kPairConditionColumns);
        out.scale = find_pair_column(record.fields, kPairScaleColumns);
        if (out.source < 0 || out.target < 0)
          throw InputError(path, where + ": the header (" + trimmed + ") has no " +
                                     (out.source < 0 ? "source_interval (or source)" : "target_speaker (or target, style)") +
                                     " column; name the columns source_interval,target_speaker[,condition], or leave the header out");
        continue;
      }
    }
    if (!out.has_header && out.records.empty())
      // Said, since a header the reader does not know (src,speaker) reads as the first pair.
      log_info(path + ": line " + std::to_string(record.line) + " names none of the pair columns (source_interval, " +
               "target_speaker, ...): read as a file without a header, whose rows are source_interval,target_speaker[,condition]");
    out.records.push_back(std::move(record));
  }
  if (first) throw InputError(path, std::string("the pairs file is empty (expected ") + kLayout + ")");
  if (out.has_header && out.records.empty())
    throw InputError(path, "has a header and no pair (add rows with a source_interval and a target_speaker)");
  return out;
}

}  // namespace zsm
