#include "study/study_pairs.h"

#include <fstream>
#include <initializer_list>

#include "core/error.h"
#include "storage/intervals_csv.h"

namespace zsm {

std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the pairs file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "empty pairs file (expected a header with source and target_speaker columns)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto header = split_csv_line(line);
  auto find = [&](std::initializer_list<const char*> names) -> int {
    for (const char* n : names)
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == n) return static_cast<int>(i);
    return -1;
  };
  const int source = find({"source", "source_interval"}), target = find({"style", "target_speaker", "target"});
  const int reference = find({"reference", "reference_interval"}), condition = find({"condition"});
  if (source < 0 || target < 0)
    throw InputError(path, "the pairs file needs a source (or source_interval) and a target_speaker (or style) column");
  std::vector<StudyPairRow> rows;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto f = split_csv_line(line);
    auto get = [&](int col) { return col >= 0 && static_cast<std::size_t>(col) < f.size() ? f[static_cast<std::size_t>(col)] : std::string(); };
    StudyPairRow r{number, get(source), get(target), get(reference), get(condition)};
    if (r.source_id.empty() || r.target_speaker.empty()) {
      problems.push_back(path + ": line " + std::to_string(number) + ": needs a source interval and a target speaker");
      continue;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace zsm
