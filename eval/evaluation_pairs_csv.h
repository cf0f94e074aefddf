#pragma once
// PAIRS.csv: the (source interval, target speaker[, condition]) pairs to evaluate, one a row, read
// as every pairs file is (storage/pairs_csv.h): with a header row, columns are found by name
// (source_interval or source, target_speaker or target or style, optional condition; other columns
// such as source_speaker or file are ignored), so the synthetic corpus' counterfactuals.csv and
// eval_pairs.csv, and a study's pairs, read as they are; without one, the columns are
// source_interval,target_speaker[,condition]. A style_scale column (synthesize --pairs') must hold
// 1 or nothing: a counterfactual is the target's own style. Source ids written as floats by pandas
// ("102000.0") read as the whole numbers they are (storage/pair_columns.h).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "eval/target_condition.h"

namespace zsm {

struct EvaluationPairRow {
  std::string source_interval;
  std::string target_speaker;
  std::optional<TargetCondition> condition;  // absent: taken from the speakers manifest
  std::size_t line = 0;                      // 1-based, for messages
};

struct EvaluationPairsCsv {
  std::vector<EvaluationPairRow> rows;  // the good rows, in file order
  // One message per bad row: "<path>:<line>: <problem>; <what to do>".
  std::vector<std::string> bad_rows;
};

// Throws InputError as read_pairs_csv does (no readable row, a header without a source or a target
// column). Bad rows (too few fields, an empty id, an unknown condition, a pair repeated) do not
// stop the reading: each is listed in bad_rows and left out.
EvaluationPairsCsv read_evaluation_pairs_csv(const std::string& path);

}  // namespace zsm
