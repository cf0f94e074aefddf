#include "study/study_pairs.h"

#include "core/error.h"
#include "storage/header_csv.h"

namespace zsm {

std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems) {
  const HeaderCsv csv =
      read_header_csv(path, "cannot read the pairs file", "empty pairs file (expected a header with source and target_speaker columns)");
  const int source = csv.column({"source", "source_interval"}), target = csv.column({"style", "target_speaker", "target"});
  const int reference = csv.column({"reference", "reference_interval"}), condition = csv.column({"condition"});
  if (source < 0 || target < 0)
    throw InputError(path, "the pairs file needs a source (or source_interval) and a target_speaker (or style) column");
  std::vector<StudyPairRow> rows;
  for (const auto& rec : csv.records) {
    StudyPairRow r{rec.line, rec.field(source), rec.field(target), rec.field(reference), rec.field(condition)};
    if (r.source_id.empty() || r.target_speaker.empty()) {
      problems.push_back(path + ": line " + std::to_string(rec.line) + ": needs a source interval and a target speaker");
      continue;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace zsm
