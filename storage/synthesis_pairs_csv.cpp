#include "storage/synthesis_pairs_csv.h"

#include "core/error.h"
#include "core/text_case.h"
#include "storage/header_csv.h"
#include "storage/pair_columns.h"

namespace zsm {

std::vector<SynthesisPairRow> read_synthesis_pairs_csv(const std::string& path, double default_scale, std::vector<std::string>& problems) {
  const HeaderCsv csv = read_header_csv(path, "cannot read the pairs file", "empty pairs file (expected the header source,style[,style_scale])");
  const int source_col = find_pair_column(csv.header, kPairSourceColumns), style_col = find_pair_column(csv.header, kPairTargetColumns);
  const int scale_col = find_pair_column(csv.header, kPairScaleColumns);
  if (const std::string repeated = repeated_pair_column(csv.header); !repeated.empty()) throw InputError(path, repeated);
  if (source_col < 0 || style_col < 0)
    throw InputError(path, "the pairs file needs a header naming the columns source (or source_interval) and style (or target_speaker, "
                           "target), and optionally style_scale" + separator_hint(csv.header));
  if (csv.records.empty()) throw InputError(path, "has a header and no pair (add rows source,style[,style_scale])");
  std::vector<SynthesisPairRow> rows;
  for (const auto& rec : csv.records) {
    SynthesisPairRow r;
    r.line = rec.line;
    r.scale = default_scale;
    r.source = pair_interval_id(rec.field(source_col));
    r.style = trim_whitespace(rec.field(style_col));
    const std::string where = path + ": line " + std::to_string(rec.line) + ": ";
    if (r.source.empty() || r.style.empty()) {
      problems.push_back(where + "needs a source and a style");
      continue;
    }
    if (const std::string s = trim_whitespace(rec.field(scale_col)); !s.empty()) {
      const auto scale = parse_finite_double(s);
      if (!scale) {
        problems.push_back(where + "style_scale \"" + s + "\" is not a finite number");
        continue;
      }
      r.scale = *scale;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace zsm
