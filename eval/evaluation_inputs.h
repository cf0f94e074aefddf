#pragma once
// What the objective evaluation (paper section 4.1) reads, as plain buffers, and the interface
// through which systems (the model, its ablations, baselines) give their poses. No torch, no
// files: the caller (the evaluate command) loads intervals, runs the model and fills these.
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/target_condition.h"
#include "core/array2d.h"

namespace zsm {

// One stretch of a speaker's own gestures, with the content features of the same frames
// (eval/content_features.h; may be empty when no retrieval baseline runs).
struct SpeakerSegment {
  std::string interval_id;
  Array2D<double> pose;          // (S, 2J)
  std::vector<double> content;
};

// One evaluation pair: the content of a source interval performed in a target speaker's style.
struct EvaluationCase {
  std::string source_interval;
  std::string source_speaker;
  std::string target_speaker;
  TargetCondition condition = TargetCondition::seen;
  Array2D<double> source_pose;  // (T, 2J): the source speaker's own gestures on the interval
  // Content features of the source, one vector per window of EvaluationInputs::window_frames
  // frames from frame 0 (eval/content_features.h content_feature_windows); for retrieval.
  std::vector<std::vector<double>> source_content;
  // The counterfactual ground truth when the corpus has one (synthetic corpus): the source's
  // content in the target's style, (T, 2J).
  std::optional<Array2D<double>> ground_truth;
};

struct EvaluationInputs {
  // PATS joint id behind each pose column pair: column k is the x of joints[k], J + k its y.
  std::vector<int> joints;
  double fps = 15.0;
  std::size_t window_frames = 64;  // the model's segment length; the retrieval window
  std::vector<EvaluationCase> cases;
  // Each target speaker's own gestures: its style reference (the target's behaviour metrics and
  // pose distribution) and the material of the mean-pose and retrieval baselines. Pass segments
  // that are not the pairs' source intervals: the speaker's train-split segments.
  std::map<std::string, std::vector<SpeakerSegment>> speaker_segments;
};

// reference: the ground truth itself (eval/baseline_systems.h counterfactual_reference), no system
// to compare against but the bound on what the measures can show.
enum class SystemRole { model, ablation, baseline, reference };
const char* system_role_name(SystemRole role);

// One (T_i, 2J) pose array per case, T_i = cases[i].source_pose.rows, in case order.
using SystemPoses = std::vector<Array2D<double>>;

// A system under evaluation. `generate` sees every case at once, so a model can batch its calls.
// Errors it throws (zsm::Error) name the system's problem; the evaluation adds the system's name.
struct PoseSystem {
  std::string name;
  SystemRole role = SystemRole::baseline;
  std::function<SystemPoses(const EvaluationInputs&)> generate;
};

// Per case: system name -> its poses for that case.
using CasePoses = std::map<std::string, Array2D<double>>;

// Runs each system and checks what it gives back (one array per case, each (T_i, 2J), finite):
// Error naming the system and the case otherwise.
std::vector<CasePoses> run_pose_systems(const EvaluationInputs& inputs, const std::vector<PoseSystem>& systems);

}  // namespace zsm
