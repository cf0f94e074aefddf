#include "synth/spoken_interval.h"

#include <algorithm>
#include <cmath>

#include "synth/content_random.h"
#include "synth/speech_synthesizer.h"

namespace zsm::synth {
namespace {

constexpr double kFps = 15.0;

double rms(const std::vector<float>& a, std::size_t from, std::size_t to) {
  to = std::min(to, a.size());
  if (to <= from) return 0.0;
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += static_cast<double>(a[i]) * a[i];
  return std::sqrt(s / static_cast<double>(to - from));
}

// Last sample louder than a small threshold, or `from` when none.
std::size_t voiced_end(const std::vector<float>& a, std::size_t from) {
  for (std::size_t i = a.size(); i > from; --i)
    if (std::abs(a[i - 1]) > 0.01f) return i;
  return from;
}

}  // namespace

SpokenInterval speak_interval(std::uint64_t content_seed, const SpeakerStyle& speaker, double target_seconds) {
  SpokenInterval out;
  out.timeline.content_seed = content_seed;
  ContentRandom text_random(content_seed, "text");
  const VoiceSettings voice{speaker.voice, speaker.pitch, speaker.pitch_range, speaker.rate_wpm};
  std::vector<std::size_t> word_start_samples;
  std::vector<std::size_t> word_end_samples;
  int sentences = 0;
  while (true) {
    const Sentence sentence = generate_sentence(text_random, speaker.talk_show_preference);
    const std::string text = sentence.text();
    SynthesizedSpeech speech = synthesize_speech(text, voice);
    out.sample_rate = speech.sample_rate;
    const std::size_t offset = out.audio.size();
    out.audio.insert(out.audio.end(), speech.samples.begin(), speech.samples.end());
    const std::size_t end_of_voice = voiced_end(out.audio, offset);
    // Map events to the sentence's words by their position in the text.
    std::vector<std::size_t> word_offsets;
    {
      std::size_t pos = 0;
      for (std::size_t w = 0; w < sentence.words.size(); ++w) {
        word_offsets.push_back(pos);
        pos += vocabulary()[static_cast<std::size_t>(sentence.words[w])].text.size() + 1;
      }
    }
    std::vector<std::int64_t> start(sentence.words.size(), -1);
    for (const WordEvent& ev : speech.words) {
      std::size_t w = 0;
      while (w + 1 < word_offsets.size() && word_offsets[w + 1] <= static_cast<std::size_t>(std::max(0, ev.text_position))) ++w;
      if (start[w] < 0) start[w] = ev.sample;
    }
    // A word espeak did not announce (should not happen) starts where the previous one did.
    for (std::size_t w = 0; w < start.size(); ++w)
      if (start[w] < 0) start[w] = w ? start[w - 1] : 0;
    for (std::size_t w = 0; w < sentence.words.size(); ++w) {
      const auto s = offset + static_cast<std::size_t>(start[w]);
      const std::size_t e = w + 1 < start.size() ? offset + static_cast<std::size_t>(start[w + 1]) : end_of_voice;
      TimedWord tw;
      tw.vocabulary_index = sentence.words[w];
      const VocabularyWord& vw = vocabulary()[static_cast<std::size_t>(tw.vocabulary_index)];
      tw.word_class = vw.word_class;
      tw.number_value = vw.number_value;
      out.timeline.words.push_back(tw);
      word_start_samples.push_back(s);
      word_end_samples.push_back(std::max(e, s + 1));
    }
    if (!out.transcript.empty()) out.transcript += ' ';
    out.transcript += text;
    ++sentences;
    // Pause between sentences (content, not style).
    const auto pause = static_cast<std::size_t>(text_random.uniform(0.15, 0.5) * out.sample_rate);
    out.audio.insert(out.audio.end(), pause, 0.0f);
    if (static_cast<double>(out.audio.size()) / out.sample_rate >= target_seconds || sentences >= 12) break;
  }
  // Whole frames only: the audio is exactly frames / 15 s.
  const auto frames = static_cast<std::size_t>(std::floor(static_cast<double>(out.audio.size()) * kFps / out.sample_rate));
  out.audio.resize(static_cast<std::size_t>(std::llround(static_cast<double>(frames) * out.sample_rate / kFps)), 0.0f);
  out.timeline.frames = frames;

  // Loudness per word: RMS in dB relative to the loudest word, mapped from [-20, 0] dB to [0, 1].
  std::vector<double> level(out.timeline.words.size());
  double loudest = -200;
  for (std::size_t w = 0; w < level.size(); ++w) {
    level[w] = 20 * std::log10(rms(out.audio, word_start_samples[w], word_end_samples[w]) + 1e-9);
    loudest = std::max(loudest, level[w]);
  }
  for (std::size_t w = 0; w < level.size(); ++w) {
    TimedWord& tw = out.timeline.words[w];
    tw.start_s = static_cast<double>(word_start_samples[w]) / out.sample_rate;
    tw.end_s = static_cast<double>(word_end_samples[w]) / out.sample_rate;
    tw.energy = std::clamp((level[w] - (loudest - 20)) / 20, 0.0, 1.0);
    tw.stressed = tw.word_class != WordClass::kFunction || tw.energy > 0.85;
  }
  return out;
}

std::vector<std::int64_t> silence_mask(const std::vector<float>& audio, int sample_rate, std::size_t frames) {
  const std::size_t n = 2 * frames;
  std::vector<std::int64_t> out(n, 1);
  if (sample_rate <= 0) return out;
  std::vector<double> level(n);
  double loudest = -200;
  for (std::size_t h = 0; h < n; ++h) {
    const auto from = static_cast<std::size_t>(static_cast<double>(h) * sample_rate / (2 * kFps));
    const auto to = static_cast<std::size_t>(static_cast<double>(h + 1) * sample_rate / (2 * kFps));
    level[h] = 20 * std::log10(rms(audio, from, to) + 1e-9);
    loudest = std::max(loudest, level[h]);
  }
  for (std::size_t h = 0; h < n; ++h) out[h] = (level[h] < loudest - 35 || level[h] < -60) ? 1 : 0;
  return out;
}

}  // namespace zsm::synth
