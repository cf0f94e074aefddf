#include "study/study_pairs.h"

#include <map>
#include <utility>

#include "core/error.h"
#include "core/style_spec_operators.h"
#include "core/text_case.h"
#include "storage/pair_columns.h"
#include "storage/pairs_csv.h"

namespace zsm {

std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems) {
  const PairsCsv table = read_pairs_csv(path);
  std::vector<StudyPairRow> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> line_of;  // (source, target) -> its first line
  for (const auto& rec : table.records) {
    StudyPairRow r{rec.line, pair_interval_id(rec.field(table.source)), rec.field(table.target),
                   pair_interval_id(rec.field(table.reference)), to_lower_ascii(rec.field(table.condition))};
    const std::string where = path + ": line " + std::to_string(rec.line) + ": ";
    if (const std::string layout = table.layout_problem(rec); !layout.empty()) {
      problems.push_back(where + layout);
      continue;
    }
    if (const std::string missing = table.missing_pair_problem(rec, "target speaker"); !missing.empty()) {
      problems.push_back(where + missing);
      continue;
    }
    if (holds_style_spec_operator(r.target_speaker)) {
      problems.push_back(where + "the target \"" + r.target_speaker + "\" is a style mix or a vector, not one speaker: a study shows " +
                         "one target speaker's own gestures as the Reference");
      continue;
    }
    if (const std::string scaled = unscaled_pair_problem(rec.field(table.scale), "a study"); !scaled.empty()) {
      problems.push_back(where + scaled);
      continue;
    }
    // The key's figures are split by condition: a misspelt one would be a condition of its own.
    if (!r.condition.empty() && r.condition != "seen" && r.condition != "unseen") {
      problems.push_back(where + "condition \"" + r.condition + "\" is neither seen nor unseen; write one of the two, or leave it " +
                         "empty to take the bank's");
      continue;
    }
    // The same pair twice would be two identical stimuli, and count twice in the scores.
    if (const auto [it, first] = line_of.emplace(std::pair{r.source_id, r.target_speaker}, rec.line); !first) {
      problems.push_back(path + ": line " + std::to_string(rec.line) + ": repeats the pair of line " + std::to_string(it->second) +
                         " (" + r.source_id + ", " + r.target_speaker + "): left out");
      continue;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace zsm
