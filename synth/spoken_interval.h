#pragma once
// One interval of synthetic speech: sentences from the grammar in the speaker's lexical style,
// spoken by espeak-ng in the speaker's voice, and the content timeline taken from that audio
// (word times from the synthesis events, word loudness from the samples).
#include <cstdint>
#include <string>
#include <vector>

#include "synth/content_timeline.h"
#include "synth/sentence_grammar.h"
#include "synth/speaker_style.h"

namespace zsm::synth {

struct SpokenInterval {
  std::vector<float> audio;  // mono, exactly frames / 15 s long
  int sample_rate = 0;       // espeak-ng's rate, 22050 Hz
  std::string transcript;
  ContentTimeline timeline;
};

// Sentences are added until the audio reaches `target_seconds` (the interval is then a little
// longer: it ends after the last sentence and a short pause). All choices come from `content_seed`
// and the speaker's lexical preference; espeak-ng is called under its global lock.
SpokenInterval speak_interval(std::uint64_t content_seed, const SpeakerStyle& speaker, double target_seconds);

// PATS audio/silence: (2 * frames) values, one per 1/30 s; 1 where that half-frame is mostly
// non-speech (its RMS level more than 35 dB below the interval's loudest half-frame, or below an
// absolute floor).
std::vector<std::int64_t> silence_mask(const std::vector<float>& audio, int sample_rate, std::size_t frames);

}  // namespace zsm::synth
