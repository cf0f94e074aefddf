#pragma once
// Real synthetic speech from Debian's libespeak-ng, with word timings taken from the synthesis
// events. espeak-ng's C API is process-global and not thread-safe: every call here takes one
// process-wide lock, so callers may come from any thread but synthesis runs one at a time.
#include <cstdint>
#include <string>
#include <vector>

namespace zsm::synth {

struct VoiceSettings {
  std::string voice = "en-us";  // espeak-ng voice name, optionally with a variant ("en-us+m3")
  int pitch = 50;               // 0..100
  int pitch_range = 50;         // 0..100
  int rate_wpm = 170;           // words per minute
};

// One espeakEVENT_WORD: where the word is in the text and the sample at which it starts.
struct WordEvent {
  int text_position = 0;  // 0-based byte offset of the word in the synthesized text
  int length = 0;         // bytes
  std::int64_t sample = 0;
};

struct SynthesizedSpeech {
  std::vector<float> samples;  // mono, [-1, 1]
  int sample_rate = 0;         // espeak-ng's native rate (22050 Hz)
  std::vector<WordEvent> words;
};

// Synthesizes `text` (UTF-8) with the given voice. Throws zsm::Error when espeak-ng cannot start
// (its data files are missing) or the voice is unknown.
SynthesizedSpeech synthesize_speech(const std::string& text, const VoiceSettings& voice);

// espeak-ng's output rate (initialises espeak-ng on first use).
int speech_sample_rate();

}  // namespace zsm::synth
