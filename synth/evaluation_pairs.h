#pragma once
// The evaluation pairs of a synthetic corpus: source intervals from the test split of seen
// speakers, each paired with a seen target speaker (other than the source) and an unseen one.
// Each pair's ground truth is the source's content in the target's style (a counterfactual).
#include <cstdint>
#include <string>
#include <vector>

#include "synth/speaker_style.h"

namespace zsm::synth {

struct CorpusIntervalEntry {
  std::string interval_id;
  int speaker = 0;     // index into the styles
  std::string split;   // train, dev, test
};

struct EvaluationPair {
  std::size_t source = 0;  // index into the intervals
  int target_speaker = 0;  // index into the styles
};

// Deterministic in `seed`. `targets_per_condition` seen and as many unseen targets per source
// interval (fewer when the corpus has fewer such speakers).
std::vector<EvaluationPair> choose_evaluation_pairs(const std::vector<CorpusIntervalEntry>& intervals,
                                                    const std::vector<SpeakerStyle>& styles, std::uint64_t seed,
                                                    int targets_per_condition = 1);

// Relative path of a counterfactual file: counterfactuals/<interval>__<speaker>.h5
std::string counterfactual_file(const std::string& interval_id, const std::string& target_speaker);

}  // namespace zsm::synth
