#pragma once
// synthesize --pairs PAIRS.csv: one (source interval, style SPEC[, style scale]) a row, read as
// every pairs file is (storage/pairs_csv.h): a header naming the columns source, style and
// optionally style_scale, or the other names of storage/pair_columns.h (source_interval,
// target_speaker, target), so that evaluate's and a study's pairs read too; or no header, and the
// columns of evaluate's headerless pairs, source_interval,target_speaker[,condition] (a condition
// means nothing to synthesize; a style scale needs its named column). Names in any case; spaces
// around values dropped; source ids written as floats by pandas ("102000.0") read as the whole
// numbers they are.
#include <cstddef>
#include <string>
#include <vector>

namespace zsm {

struct SynthesisPairRow {
  std::size_t line = 0;  // 1-based, for messages
  std::string source, style;
  double scale = 1.0;
};

// Rows without a source or a style, with a style_scale that is no finite number, or (without a
// header) with more than three fields or a third that is no condition, go to `problems`
// ("<path>: line N: ...") and are left out. Throws InputError as read_pairs_csv does.
std::vector<SynthesisPairRow> read_synthesis_pairs_csv(const std::string& path, double default_scale, std::vector<std::string>& problems);

}  // namespace zsm
