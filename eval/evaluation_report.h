#pragma once
// The objective evaluation's figures (paper section 4.1) from the systems' poses: per pair, per
// target speaker and per condition (seen / unseen target), for every system,
// - the behaviour-dynamics metrics (eval/behaviour_metrics.h) and Dist.(X, Target) per metric,
//   with the share Dist(X, T) / (Dist(Source, T) + Dist(X, T)) and the ratio Dist(X, T) /
//   Dist(Source, T), each with a bootstrap 95 % interval over the group's pairs
//   (eval/distance_share.h);
// - the Frechet distance between the system's frames and the target speaker's own frames;
// - where the pair has counterfactual ground truth: L1 and PCK (alpha 0.1, 0.2, their mean).
// The target's metrics are the mean over its segments (EvaluationInputs::speaker_segments) of
// each segment's metrics; its pose distribution pools their frames. L1, PCK and the Frechet
// distance leave out the joints Mix-StAGE masks (neck, nose, eyes); the behaviour metrics use all
// joints of the array, as the paper's "all upper-body joints".
// Output is JSON (nlohmann::ordered_json), the one source report.md and the charts are made from.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bootstrap.h"
#include "eval/evaluation_inputs.h"
#include "eval/pose_layout.h"

namespace zsm {

struct EvaluationOptions {
  int resamples = 1000;
  std::uint64_t seed = 1;
  double level = 0.95;
  std::vector<int> masked_joints = mix_stage_masked_joints();  // eval/pose_layout.h
  std::vector<int> wrists = {3, 6};
};

struct EvaluatedSystem {
  std::string name;
  SystemRole role = SystemRole::baseline;
};

// {"value", "low", "high", "n"}; NaN as null.
nlohmann::ordered_json estimate_json(const Estimate& e);

// `poses[i]` holds every system's poses for inputs.cases[i] (run_pose_systems). Keys:
// "options", "systems" [{name, role}], "metrics" [names], "pairs" [...], "conditions"
// {seen|unseen: {...}}, "targets" {speaker: {...}}. Error when a system has no poses for a case.
nlohmann::ordered_json evaluation_report(const EvaluationInputs& inputs, const std::vector<CasePoses>& poses,
                                         const std::vector<EvaluatedSystem>& systems, const EvaluationOptions& options);

}  // namespace zsm
