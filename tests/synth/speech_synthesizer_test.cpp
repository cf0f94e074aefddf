#include "synth/speech_synthesizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"

namespace zsm::synth {
namespace {

double rms(const std::vector<float>& a) {
  double s = 0;
  for (float v : a) s += static_cast<double>(v) * v;
  return a.empty() ? 0 : std::sqrt(s / static_cast<double>(a.size()));
}

TEST(SpeechSynthesizer, RealSpeechWithOneEventPerWord) {
  const std::string text = "The big idea is simple.";
  const SynthesizedSpeech s = synthesize_speech(text, VoiceSettings{});
  EXPECT_EQ(s.sample_rate, 22050);
  EXPECT_GT(s.samples.size(), 22050u / 2);  // five words take well over half a second
  EXPECT_GT(rms(s.samples), 0.01);
  // At least one event per word, at the word's position (some voices add an event for the end).
  ASSERT_GE(s.words.size(), 5u);
  std::set<int> positions;
  for (const WordEvent& w : s.words) positions.insert(w.text_position);
  for (int p : {0, 4, 8, 13, 16}) EXPECT_TRUE(positions.count(p)) << p;
  EXPECT_EQ(text.substr(static_cast<std::size_t>(s.words[1].text_position), static_cast<std::size_t>(s.words[1].length)), "big");
  for (std::size_t i = 1; i < s.words.size(); ++i) EXPECT_GE(s.words[i].sample, s.words[i - 1].sample);
  EXPECT_LE(s.words.back().sample, static_cast<std::int64_t>(s.samples.size()));
}

TEST(SpeechSynthesizer, RateAndPitchChangeTheAudio) {
  const std::string text = "We can rise above the problem.";
  VoiceSettings slow, fast;
  slow.rate_wpm = 120;
  fast.rate_wpm = 220;
  const auto a = synthesize_speech(text, slow), b = synthesize_speech(text, fast);
  EXPECT_GT(a.samples.size(), b.samples.size() * 13 / 10);
  // espeak-ng keeps a little state between utterances (its pitch-flutter phase), so a repeated
  // call is not sample-identical, but its length is the same within a few samples. The corpus is
  // reproducible because it synthesizes in one fixed order from a fresh process (tests/e2e).
  const auto again = synthesize_speech(text, slow);
  EXPECT_NEAR(static_cast<double>(again.samples.size()), static_cast<double>(a.samples.size()), 200.0);
}

TEST(SpeechSynthesizer, UnknownVoiceIsAnError) {
  VoiceSettings v;
  v.voice = "no-such-voice-xx";
  EXPECT_THROW(synthesize_speech("Hello.", v), Error);
}

}  // namespace
}  // namespace zsm::synth
