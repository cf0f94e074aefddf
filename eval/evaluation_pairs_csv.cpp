#include "eval/evaluation_pairs_csv.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <span>
#include <string_view>
#include <utility>

#include "core/error.h"
#include "core/style_spec_operators.h"
#include "core/text_case.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"
#include "storage/pair_columns.h"

namespace zsm {

EvaluationPairsCsv read_evaluation_pairs_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read the pairs file (expected CSV rows source_interval,target_speaker[,condition])");
  EvaluationPairsCsv out;
  int source_col = 0, target_col = 1, condition_col = 2, scale_col = -1;
  bool header_seen = false, first = true;
  std::map<std::pair<std::string, std::string>, std::size_t> seen_pairs;
  CsvRecordReader records(in);
  std::string line;
  std::size_t number = 0;
  const auto bad = [&](const std::string& problem) {
    out.bad_rows.push_back(path + ":" + std::to_string(number) + ": " + problem);
  };
  while (records.next(line)) {
    number = records.line();
    if (trim_whitespace(line).empty() || trim_whitespace(line)[0] == '#') continue;
    std::vector<std::string> fields = split_csv_line(line);
    for (auto& f : fields) f = trim_whitespace(f);
    if (first) {
      first = false;
      if (const std::string hint = separator_hint(fields); !hint.empty())
        throw InputError(path, "line " + std::to_string(number) + " is one field" + hint);
      // A first row that names a column is the header (a row of ids would have to call an interval
      // "source" or a speaker "target_speaker").
      const auto names_a_column = [&](std::span<const std::string_view> names) { return find_pair_column(fields, names) >= 0; };
      if (names_a_column(kPairSourceColumns) || names_a_column(kPairTargetColumns) || names_a_column(kPairConditionColumns)) {
        header_seen = true;
        if (const std::string repeated = repeated_pair_column(fields); !repeated.empty())
          throw InputError(path, "line " + std::to_string(number) + ": " + repeated);
        source_col = find_pair_column(fields, kPairSourceColumns);
        target_col = find_pair_column(fields, kPairTargetColumns);
        condition_col = find_pair_column(fields, kPairConditionColumns);
        scale_col = find_pair_column(fields, kPairScaleColumns);
        if (source_col < 0 || target_col < 0)
          throw InputError(path, "line " + std::to_string(number) + ": the header (" + line + ") has no " +
                                     (source_col < 0 ? "source_interval (or source)" : "target_speaker (or target, style)") +
                                     " column; name the columns source_interval,target_speaker[,condition], or leave the header out");
        continue;
      }
    }
    const std::size_t needed = static_cast<std::size_t>(std::max(source_col, target_col)) + 1;
    if (fields.size() < needed) {
      bad("has " + std::to_string(fields.size()) + " field(s), needs at least " + std::to_string(needed) +
          " (source_interval,target_speaker[,condition])");
      continue;
    }
    if (!header_seen && fields.size() > 3) {
      bad("has " + std::to_string(fields.size()) + " fields; without a header row a pairs file has "
          "source_interval,target_speaker[,condition] (add a header row to carry other columns)");
      continue;
    }
    EvaluationPairRow row;
    row.line = number;
    row.source_interval = pair_interval_id(fields[static_cast<std::size_t>(source_col)]);
    row.target_speaker = fields[static_cast<std::size_t>(target_col)];
    if (row.source_interval.empty()) {
      bad("the source_interval is empty; give the interval id of the source");
      continue;
    }
    if (row.target_speaker.empty()) {
      bad("the target_speaker is empty; give the name of the target speaker");
      continue;
    }
    if (holds_style_spec_operator(row.target_speaker)) {
      bad("the target \"" + row.target_speaker + "\" is a style mix or a vector, not one speaker; evaluate measures transfer to a " +
          "speaker against that speaker's counterfactual");
      continue;
    }
    if (scale_col >= 0 && static_cast<std::size_t>(scale_col) < fields.size()) {
      if (const std::string scaled = unscaled_pair_problem(fields[static_cast<std::size_t>(scale_col)], "evaluate"); !scaled.empty()) {
        bad(scaled);
        continue;
      }
    }
    if (condition_col >= 0 && static_cast<std::size_t>(condition_col) < fields.size() &&
        !fields[static_cast<std::size_t>(condition_col)].empty()) {
      const std::string& c = fields[static_cast<std::size_t>(condition_col)];
      row.condition = parse_condition(c);
      if (!row.condition) {
        bad("condition \"" + c + "\" is neither seen nor unseen; write one of the two, or leave it empty to take it "
            "from the speakers manifest");
        continue;
      }
    }
    const auto key = std::make_pair(row.source_interval, row.target_speaker);
    const auto [it, inserted] = seen_pairs.emplace(key, number);
    if (!inserted) {
      bad("repeats the pair (" + row.source_interval + ", " + row.target_speaker + ") of line " +
          std::to_string(it->second) + "; remove one of the two");
      continue;
    }
    out.rows.push_back(std::move(row));
  }
  if (first) throw InputError(path, "the pairs file is empty (expected rows source_interval,target_speaker[,condition])");
  if (out.rows.empty() && out.bad_rows.empty()) throw InputError(path, "has a header and no pair (add rows source_interval,target_speaker[,condition])");
  return out;
}

}  // namespace zsm
