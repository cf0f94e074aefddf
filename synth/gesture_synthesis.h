#pragma once
// Gestures as a deterministic function of content and style: beat strokes on stressed words with
// an amplitude that follows the audio energy; word classes with their own shapes (up/high raises
// a hand, big/wide spreads the arms, I/me goes to the chest, numbers count on the dominant hand,
// no/not sweeps outward); rest posture, body orientation, idle sway and jitter from the style.
// Every random number comes from the content (the timeline's seed and the word index), never
// from the speaker, so the same timeline in another style is that content's exact counterfactual.
#include "core/array2d.h"
#include "synth/content_timeline.h"
#include "synth/speaker_style.h"

namespace zsm::synth {

// Image size of the figure's pixel coordinates (and of --video).
inline constexpr int kFigureImageWidth = 1280;
inline constexpr int kFigureImageHeight = 720;

struct SynthesizedPose {
  Array2D<double> data;        // (T, 104) PATS pose/data: joint 0 absolute, others relative to the neck
  Array2D<double> confidence;  // (T, 104) OpenPose-like confidence, repeated for x and y
};

SynthesizedPose synthesize_gestures(const ContentTimeline& content, const SpeakerStyle& style);

}  // namespace zsm::synth
