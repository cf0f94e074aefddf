#pragma once
// The evaluation's systems that run a checkpoint (eval/evaluation_inputs.h PoseSystem): every
// pair's whole source interval through synthesize_intervals (batched windows), in a style
// chosen per pair.
// - model_pose_system: the target speaker's style from the style bank (BankStyleResolver).
// - model_pose_system with the source speaker's style: the same model without transfer.
// - ablations: models trained with fewer style modalities; no bank holds their styles, so the
//   target's style is the mean h_style of the same target segments the evaluation uses, which is
//   what `style build` stores as a speaker's mean.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eval/evaluation_inputs.h"
#include "model/interval_features.h"

namespace zsm {

class ZsmstmRunner;

// Style vector of case i (Error when there is none: the evaluation reports it for the system).
using CaseStyleFn = std::function<std::vector<float>(std::size_t case_index)>;

// `sources[i]`: case i's model inputs (whole interval, frames = the case's T).
PoseSystem model_pose_system(const std::string& name, SystemRole role, const ZsmstmRunner& runner,
                             const std::vector<const IntervalFeatures*>& sources, CaseStyleFn style,
                             std::size_t max_batch_windows = 32);

// Mean segment style per speaker, from the runner (one batched pass per chunk of segments).
std::map<std::string, std::vector<float>> speaker_styles(const ZsmstmRunner& runner,
                                                         const std::map<std::string, std::vector<IntervalFeatures>>& segments,
                                                         std::size_t max_batch = 32);

}  // namespace zsm
