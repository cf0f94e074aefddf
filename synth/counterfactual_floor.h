#pragma once
// The L1 floor of a synthetic corpus' evaluation pairs: how close to the counterfactual ground
// truth any model can get that sees the source's speech and text and knows the target's style
// exactly, but not the generator's per-interval random draws (synth/redrawn_gestures.h), on
// average over those draws and as far as N redraws estimate it (more draws, a lower floor). Per pair:
// - floor: the median of `draws` redraws (the best L1 prediction from what the inputs carry);
// - one redraw: the mean L1 of single redraws (the first 8, or `draws` when fewer), what a perfect
//   sampler of the target's style would score on average;
// - source: the source speaker's own gestures (evaluate's "source" baseline);
// - the floor's speed against the truth's (mean |frame difference|), since the median moves less.
// L1 is evaluate's (eval/pose_accuracy.h): pose/normalize px over `joints` less `masked_joints`.
//
// It reads what synth-corpus writes (docs/synthetic-corpus.md): counterfactuals.csv, style_params.csv,
// manifests/word_timings.csv, processed/<speaker>/<interval>.h5 (pose/normalize and the
// corpus_seed and content_seed attributes) and the counterfactual files. The speakers are drawn
// again from the corpus seed and must have style_params.csv's names; each pair's own draws must
// reproduce its counterfactual (to 0.01 px): both check that the corpus is this generator's. A pair
// that fails either, or whose files cannot be read or hold non-finite poses, is listed in
// `failures` (with the file and the problem) and left out; the others are measured. A missing or
// malformed manifest throws InputError naming the file.
#include <cstddef>
#include <string>
#include <vector>

#include "eval/pose_layout.h"

namespace zsm::synth {

struct CounterfactualFloorOptions {
  std::vector<int> joints = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 31};  // the `cpu` config's
  std::vector<int> masked_joints = mix_stage_masked_joints();      // evaluate's
  int draws = 64;
};

struct FloorFigures {
  double source_l1 = 0, redraw_l1 = 0, floor_l1 = 0;
  double floor_speed_ratio = 0;  // the floor's mean |frame difference| / the truth's
};

struct FloorPair {
  std::string source_interval, source_speaker, target_speaker, condition;
  std::size_t frames = 0;
  double reproduction_l1 = 0;  // the pair's own draws against its counterfactual: ~0
  FloorFigures figures;
};

struct FloorCondition {
  std::string condition;  // "seen", "unseen"
  std::size_t pairs = 0;
  FloorFigures mean;      // means over the condition's pairs
};

struct CounterfactualFloor {
  std::vector<FloorPair> pairs;
  std::vector<FloorCondition> conditions;  // in the order first met
  std::vector<std::string> failures;       // "<file>: <problem>" per pair left out
};

CounterfactualFloor counterfactual_floor(const std::string& corpus_root, const CounterfactualFloorOptions& options);

}  // namespace zsm::synth
