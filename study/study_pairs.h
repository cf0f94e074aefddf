#pragma once
// The pairs a study is made of, from a pairs file (storage/pairs_csv.h): the source interval
// (column source_interval or source), the target style speaker (target_speaker, target or style),
// and optionally the Reference interval (reference_interval or reference) and a condition
// (condition); storage/pair_columns.h. A corpus' manifests/eval_pairs.csv
// (source_interval,source_speaker,target_speaker,condition,file) and evaluate's pairs, with or
// without a header, read as they are.
#include <cstddef>
#include <string>
#include <vector>

namespace zsm {

struct StudyPairRow {
  std::size_t line = 0;  // 1-based line in the CSV
  std::string source_id, target_speaker, reference_id, condition;
};

// A style_scale column (synthesize --pairs') must hold 1 or nothing: the Reference shows the
// target's own style. Interval ids written as floats by pandas ("102000.0") read as whole numbers.
// Rows that lack a source or a target, a scale other than 1, more than three fields without a
// header, and repeats of a (source, target) pair, go to `problems`
// ("<file>: line N: ..."). Throws InputError as read_pairs_csv does.
std::vector<StudyPairRow> read_study_pairs(const std::string& path, std::vector<std::string>& problems);

}  // namespace zsm
