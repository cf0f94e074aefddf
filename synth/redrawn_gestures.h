#pragma once
// The same content in the same style with other random draws: the timeline (words, times, word
// classes, loudness) and the style stay, the seed of everything the generator draws per interval
// (whether a word carries a stroke, which hand, its size and target offsets, the sway phase, the
// noise) changes. No input of a model carries those draws, so the per-entry median of many
// redraws is the best prediction under L1 that speech, text and an exact style allow: its L1 to
// the counterfactual is the corpus' floor (synth/counterfactual_floor.h).
#include <cstdint>

#include "core/array2d.h"
#include "synth/content_timeline.h"
#include "synth/speaker_style.h"

namespace zsm::synth {

// Redraw `k` (k >= 1; 0 would be the interval's own draws) as pose/normalize, (T, 104).
Array2D<double> redrawn_pose(const ContentTimeline& content, const SpeakerStyle& style, std::uint64_t k);

// Per entry, the median of redraws 1..draws (draws >= 1; with an even count, the upper of the two
// middle values). Throws Error when draws < 1.
Array2D<double> median_of_redraws(const ContentTimeline& content, const SpeakerStyle& style, int draws);

}  // namespace zsm::synth
