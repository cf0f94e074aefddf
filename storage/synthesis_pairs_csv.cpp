#include "storage/synthesis_pairs_csv.h"

#include "core/error.h"
#include "core/text_case.h"
#include "storage/header_csv.h"
#include "storage/pair_columns.h"
#include "storage/pairs_csv.h"

namespace zsm {

std::vector<SynthesisPairRow> read_synthesis_pairs_csv(const std::string& path, double default_scale, std::vector<std::string>& problems) {
  const PairsCsv table = read_pairs_csv(path);
  std::vector<SynthesisPairRow> rows;
  for (const auto& rec : table.records) {
    SynthesisPairRow r;
    r.line = rec.line;
    r.scale = default_scale;
    r.source = pair_interval_id(rec.field(table.source));
    r.style = rec.field(table.target);
    const std::string where = path + ": line " + std::to_string(rec.line) + ": ";
    if (const std::string layout = table.layout_problem(rec); !layout.empty()) {
      problems.push_back(where + layout);
      continue;
    }
    if (const std::string missing = table.missing_pair_problem(rec, "style"); !missing.empty()) {
      problems.push_back(where + missing);
      continue;
    }
    if (!table.has_header) {
      // evaluate's layout: a third field is a condition, which synthesize has no use for; a number
      // there was most likely meant as a style scale, which needs its column named.
      const std::string c = to_lower_ascii(rec.field(table.condition));
      if (!c.empty() && c != "seen" && c != "unseen") {
        problems.push_back(where + "the third field \"" + rec.field(table.condition) + "\" of a file without a header is a " +
                           "condition (seen or unseen); to give a style scale, add the header source,style,style_scale");
        continue;
      }
    }
    if (const std::string s = rec.field(table.scale); !s.empty()) {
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
