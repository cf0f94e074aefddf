#include "study/study_pairs.h"

#include <map>
#include <utility>

#include "core/error.h"
#include "storage/header_csv.h"
#include "storage/pair_columns.h"

namespace zsm {

std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems) {
  const HeaderCsv csv =
      read_header_csv(path, "cannot read the pairs file", "empty pairs file (expected a header with source and target_speaker columns)");
  const int source = find_pair_column(csv.header, kPairSourceColumns), target = find_pair_column(csv.header, kPairTargetColumns);
  const int reference = find_pair_column(csv.header, kPairReferenceColumns), condition = find_pair_column(csv.header, kPairConditionColumns);
  if (const std::string repeated = repeated_pair_column(csv.header); !repeated.empty()) throw InputError(path, repeated);
  if (source < 0 || target < 0)
    throw InputError(path, "the pairs file needs a source_interval (or source) and a target_speaker (or target, style) column");
  std::vector<StudyPairRow> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> line_of;  // (source, target) -> its first line
  for (const auto& rec : csv.records) {
    StudyPairRow r{rec.line, rec.field(source), rec.field(target), rec.field(reference), rec.field(condition)};
    if (r.source_id.empty() || r.target_speaker.empty()) {
      problems.push_back(path + ": line " + std::to_string(rec.line) + ": needs a source interval and a target speaker");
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
