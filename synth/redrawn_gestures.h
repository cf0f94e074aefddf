#pragma once
// The same content in the same style with other random draws: the timeline (words, times, word
// classes, loudness) and the style stay, the seed of everything the generator draws per interval
// (whether a word carries a stroke, which hand, its size and target offsets, the sway and breathing
// phase, the noise) changes. No speech or text input carries those draws (the source speaker's
// own pose does: it was drawn with them), so the per-entry median of many redraws is the best
// prediction under L1, on average over the draws, that speech, text and an exact style allow: its
// L1 to the counterfactual is the corpus' floor (synth/counterfactual_floor.h).
#include <cstdint>
#include <vector>

#include "core/array2d.h"
#include "synth/content_timeline.h"
#include "synth/speaker_style.h"

namespace zsm::synth {

// Redraw number `k` (any k; each gives its own draws, none the interval's own) as pose/normalize,
// (T, 104).
Array2D<double> redrawn_pose(const ContentTimeline& content, const SpeakerStyle& style, std::uint64_t k);

// Per entry, the median of `poses` (all the same shape; with an even count, the upper of the two
// middle values, which minimises L1 as well). Throws Error when `poses` is empty or shapes differ.
Array2D<double> per_entry_median(const std::vector<Array2D<double>>& poses);

}  // namespace zsm::synth
