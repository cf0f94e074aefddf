#include "eval/evaluation_pairs_csv.h"

#include <map>
#include <utility>

#include "core/error.h"
#include "core/style_spec_operators.h"
#include "core/text_case.h"
#include "storage/pair_columns.h"
#include "storage/pairs_csv.h"

namespace zsm {

EvaluationPairsCsv read_evaluation_pairs_csv(const std::string& path) {
  const PairsCsv table = read_pairs_csv(path);
  EvaluationPairsCsv out;
  std::map<std::pair<std::string, std::string>, std::size_t> seen_pairs;
  for (const auto& record : table.records) {
    const auto bad = [&](const std::string& problem) {
      out.bad_rows.push_back(path + ": line " + std::to_string(record.line) + ": " + problem);
    };
    if (const std::string layout = table.layout_problem(record); !layout.empty()) {
      bad(layout);
      continue;
    }
    if (const std::string missing = table.missing_pair_problem(record, "target speaker"); !missing.empty()) {
      bad(missing);
      continue;
    }
    EvaluationPairRow row;
    row.line = record.line;
    row.source_interval = pair_interval_id(record.field(table.source));
    row.target_speaker = record.field(table.target);
    if (holds_style_spec_operator(row.target_speaker)) {
      bad("the target \"" + row.target_speaker + "\" is a style mix or a vector, not one speaker; evaluate measures transfer to a " +
          "speaker against that speaker's counterfactual");
      continue;
    }
    if (const std::string scaled = unscaled_pair_problem(record.field(table.scale), "evaluate"); !scaled.empty()) {
      bad(scaled);
      continue;
    }
    if (const std::string c = record.field(table.condition); !c.empty()) {
      row.condition = parse_condition(c);
      if (!row.condition) {
        bad("condition \"" + c + "\" is neither seen nor unseen; write one of the two, or leave it empty to take it "
            "from the speakers manifest");
        continue;
      }
    }
    const auto key = std::make_pair(row.source_interval, row.target_speaker);
    const auto [it, inserted] = seen_pairs.emplace(key, record.line);
    if (!inserted) {
      bad("repeats the pair (" + row.source_interval + ", " + row.target_speaker + ") of line " +
          std::to_string(it->second) + "; remove one of the two");
      continue;
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace zsm
