#include "study/study_pairs.h"

#include <map>
#include <utility>

#include "core/error.h"
#include "core/style_spec_operators.h"
#include "core/text_case.h"
#include "storage/header_csv.h"
#include "storage/pair_columns.h"

namespace zsm {

std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems) {
  const HeaderCsv csv =
      read_header_csv(path, "cannot read the pairs file", "empty pairs file (expected a header with source and target_speaker columns)");
  const int source = find_pair_column(csv.header, kPairSourceColumns), target = find_pair_column(csv.header, kPairTargetColumns);
  const int reference = find_pair_column(csv.header, kPairReferenceColumns), condition = find_pair_column(csv.header, kPairConditionColumns);
  const int scale = find_pair_column(csv.header, kPairScaleColumns);
  if (const std::string repeated = repeated_pair_column(csv.header); !repeated.empty()) throw InputError(path, repeated);
  if (source < 0 || target < 0)
    throw InputError(path, "the pairs file needs a header naming a source_interval (or source) and a target_speaker (or target, style) "
                           "column" + separator_hint(csv.header));
  std::vector<StudyPairRow> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> line_of;  // (source, target) -> its first line
  for (const auto& rec : csv.records) {
    StudyPairRow r{rec.line, pair_interval_id(rec.field(source)), trim_whitespace(rec.field(target)),
                   pair_interval_id(rec.field(reference)), to_lower_ascii(trim_whitespace(rec.field(condition)))};
    const std::string where = path + ": line " + std::to_string(rec.line) + ": ";
    if (r.source_id.empty() || r.target_speaker.empty()) {
      problems.push_back(where + "needs a source interval and a target speaker");
      continue;
    }
    if (holds_style_spec_operator(r.target_speaker)) {
      problems.push_back(where + "the target \"" + r.target_speaker + "\" is a style mix or a vector, not one speaker: a study shows " +
                         "one target speaker's own gestures as the Reference");
      continue;
    }
    if (const std::string scaled = unscaled_pair_problem(rec.field(scale), "a study"); !scaled.empty()) {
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
  if (csv.records.empty()) throw InputError(path, "has a header and no pair (add rows with a source_interval and a target_speaker)");
  return rows;
}

}  // namespace zsm
