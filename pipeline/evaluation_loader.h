#pragma once
// Gathers what `evaluate` measures from a catalog: the pairs' source intervals (the model's
// inputs, read once per interval), each target speaker's own segments (its style reference and
// the baselines' material) and the counterfactual ground truth, as eval/evaluation_inputs.h's
// plain buffers. A pair that cannot be evaluated is a message, never an exception: its source is
// not in the catalog or cannot be read, it was training material of the model, its target has no
// segments, its condition is unknown.
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "eval/evaluation_inputs.h"
#include "eval/evaluation_pairs_csv.h"
#include "model/interval_features.h"
#include "model/model_config.h"

namespace zsm {

class Catalog;

struct EvaluationLoadOptions {
  ModelConfig config;                          // the model's (joints, mel window, segment length)
  std::set<std::string> training_speakers;     // the checkpoint's; their train/dev intervals are refused as sources
  std::map<std::string, std::string> conditions;  // speaker -> seen|unseen, for rows that name none
  // (source_interval, target_speaker) -> ground-truth file (absolute), from counterfactuals.csv
  std::map<std::pair<std::string, std::string>, std::string> ground_truth_files;
  std::size_t max_target_segments = 64;        // per target: non-overlapping segments, evenly picked
};

struct EvaluationLoad {
  EvaluationInputs inputs;
  // Per case (same order): the source's model inputs (whole interval, frames = the case's T).
  std::vector<const IntervalFeatures*> source_features;
  // Per target speaker: the model inputs of its segments (ablations embed styles from them).
  std::map<std::string, std::vector<IntervalFeatures>> target_features;
  std::vector<std::string> failures;  // one message per pair left out
  // Storage behind source_features.
  std::map<std::string, IntervalFeatures> sources;
};

// counterfactuals.csv (source_interval,target_speaker,...,file; file relative to `root`).
// Empty when the file does not exist. InputError when it exists but lacks the columns.
std::map<std::pair<std::string, std::string>, std::string> read_ground_truth_index(const std::string& csv_path,
                                                                                  const std::string& root);

EvaluationLoad load_evaluation(const Catalog& catalog, const std::vector<EvaluationPairRow>& pairs,
                               const EvaluationLoadOptions& options);

}  // namespace zsm
