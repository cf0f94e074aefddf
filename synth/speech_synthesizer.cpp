#include "synth/speech_synthesizer.h"

#include <espeak-ng/speak_lib.h>

#include <mutex>

#include "core/error.h"

namespace zsm::synth {
namespace {

std::mutex& espeak_mutex() {
  static std::mutex m;
  return m;
}

// The synthesis in progress; only touched under espeak_mutex().
SynthesizedSpeech* g_current = nullptr;
std::int64_t g_call_start = 0;

int on_synth(short* wav, int count, espeak_EVENT* events) {
  if (!g_current) return 0;
  for (espeak_EVENT* ev = events; ev && ev->type != espeakEVENT_LIST_TERMINATED; ++ev) {
    if (ev->type == espeakEVENT_WORD) {
      WordEvent w;
      w.text_position = ev->text_position - 1;  // espeak counts from 1
      w.length = ev->length;
      w.sample = g_call_start + ev->sample;      // espeak's sample counts from the start of the call
      g_current->words.push_back(w);
    }
  }
  if (wav && count > 0) {
    auto& s = g_current->samples;
    s.reserve(s.size() + static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) s.push_back(static_cast<float>(wav[i]) / 32768.0f);
  }
  return 0;
}

// Initialises espeak-ng once; the caller holds espeak_mutex().
int ensure_initialised_locked() {
  static int rate = 0;
  if (rate > 0) return rate;
  rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    rate = 0;
    throw Error("espeak-ng could not start (its voice data was not found): install the Debian package "
                "espeak-ng-data, or set ESPEAK_DATA_PATH to its espeak-ng-data folder");
  }
  espeak_SetSynthCallback(on_synth);
  return rate;
}

}  // namespace

int speech_sample_rate() {
  std::lock_guard<std::mutex> lock(espeak_mutex());
  return ensure_initialised_locked();
}

SynthesizedSpeech synthesize_speech(const std::string& text, const VoiceSettings& voice) {
  std::lock_guard<std::mutex> lock(espeak_mutex());
  SynthesizedSpeech out;
  out.sample_rate = ensure_initialised_locked();
  if (espeak_SetVoiceByName(voice.voice.c_str()) != EE_OK)
    throw Error("espeak-ng has no voice '" + voice.voice + "': choose one listed by `espeak-ng --voices=en`");
  espeak_SetParameter(espeakRATE, voice.rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, voice.pitch, 0);
  espeak_SetParameter(espeakRANGE, voice.pitch_range, 0);
  g_current = &out;
  g_call_start = 0;
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8,
                                        nullptr, nullptr);
  espeak_Synchronize();
  g_current = nullptr;
  if (err != EE_OK) throw Error("espeak-ng failed to synthesize \"" + text.substr(0, 40) + "...\"");
  return out;
}

}  // namespace zsm::synth
