#include "storage/speakers_manifest.h"

#include <algorithm>

#include "core/error.h"
#include "storage/header_csv.h"

namespace zsm {

std::map<std::string, std::string> read_speakers_manifest(const std::string& path) {
  const HeaderCsv csv =
      read_header_csv(path, "cannot read speakers manifest", "empty speakers manifest (expected header speaker,condition)");
  const int speaker_col = csv.column({"speaker"}), condition_col = csv.column({"condition"});
  if (speaker_col < 0 || condition_col < 0)
    throw InputError(path, "speakers manifest needs the columns speaker and condition (seen|unseen)");
  std::map<std::string, std::string> out;
  for (const auto& record : csv.records) {
    if (record.fields.size() <= static_cast<std::size_t>(std::max(speaker_col, condition_col)))
      throw InputError(path, "line " + std::to_string(record.line) + ": too few fields");
    const std::string condition = record.field(condition_col);
    if (condition != "seen" && condition != "unseen")
      throw InputError(path, "line " + std::to_string(record.line) + ": condition \"" + condition + "\" is not seen or unseen");
    out[record.field(speaker_col)] = condition;
  }
  return out;
}

}  // namespace zsm
