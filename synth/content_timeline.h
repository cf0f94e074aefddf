#pragma once
// What an interval says, as the gesture generator sees it: its words with their times (from the
// synthesis events), word classes (from the text) and loudness (from the audio), plus the seed
// from which every per-word random choice is drawn. Nothing here depends on the speaker's gesture
// style, so the same timeline rendered in another style is an exact counterfactual.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "synth/sentence_grammar.h"

namespace zsm::synth {

struct TimedWord {
  int vocabulary_index = -1;
  WordClass word_class = WordClass::kFunction;
  int number_value = 0;     // 1..5 for numbers
  double start_s = 0;       // from espeakEVENT_WORD
  double end_s = 0;         // next word's start, or the end of the sentence's voiced audio
  double energy = 0;        // 0..1: the word's RMS level in dB, relative to the loudest word of the interval
  bool stressed = false;    // content words and loud function words
};

struct ContentTimeline {
  std::uint64_t content_seed = 0;
  std::size_t frames = 0;   // T at 15 fps
  std::vector<TimedWord> words;
};

}  // namespace zsm::synth
