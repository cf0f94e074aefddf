#include "synth/spoken_interval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace zsm::synth {
namespace {

TEST(SpokenInterval, AudioIsWholeFramesAndWordsAreInside) {
  SpeakerStyle style;
  const SpokenInterval s = speak_interval(3, style, 8.0);
  ASSERT_EQ(s.sample_rate, 22050);
  EXPECT_EQ(s.audio.size(), s.timeline.frames * 1470);  // 22050 / 15
  const double seconds = static_cast<double>(s.timeline.frames) / 15.0;
  EXPECT_GE(seconds, 8.0 - 1.0 / 15);
  EXPECT_LT(seconds, 14.0);
  ASSERT_GT(s.timeline.words.size(), 10u);
  for (std::size_t i = 0; i < s.timeline.words.size(); ++i) {
    const TimedWord& w = s.timeline.words[i];
    EXPECT_GE(w.start_s, 0);
    EXPECT_GT(w.end_s, w.start_s);
    EXPECT_LE(w.start_s, seconds);
    EXPECT_GE(w.energy, 0);
    EXPECT_LE(w.energy, 1);
    if (i) {
      EXPECT_GE(w.start_s, s.timeline.words[i - 1].start_s);
    }
  }
  EXPECT_FALSE(s.transcript.empty());
  EXPECT_EQ(s.transcript.back(), '.');
}

TEST(SpokenInterval, ContentSeedDecidesTheWordsNotTheVoice) {
  SpeakerStyle slow, fast;
  slow.rate_wpm = 140;
  fast.rate_wpm = 210;
  const SpokenInterval a = speak_interval(21, slow, 9.0);
  const SpokenInterval b = speak_interval(21, slow, 9.0);
  // Same words and (within espeak-ng's carried-over flutter phase) the same timing.
  EXPECT_EQ(a.transcript, b.transcript);
  ASSERT_EQ(a.timeline.words.size(), b.timeline.words.size());
  EXPECT_NEAR(static_cast<double>(a.timeline.frames), static_cast<double>(b.timeline.frames), 1.0);
  EXPECT_NEAR(a.timeline.words.back().start_s, b.timeline.words.back().start_s, 0.05);
  const SpokenInterval c = speak_interval(22, slow, 9.0);
  EXPECT_NE(a.transcript, c.transcript);
  // A faster voice says the same first sentence in less time.
  const SpokenInterval d = speak_interval(21, fast, 9.0);
  EXPECT_EQ(a.transcript.substr(0, 20), d.transcript.substr(0, 20));
  EXPECT_LT(d.timeline.words[4].start_s, a.timeline.words[4].start_s);
}

TEST(SpokenInterval, SilenceMaskMarksPausesNotWords) {
  const SpokenInterval s = speak_interval(5, SpeakerStyle{}, 8.0);
  const auto mask = silence_mask(s.audio, s.sample_rate, s.timeline.frames);
  ASSERT_EQ(mask.size(), 2 * s.timeline.frames);
  // The middle of each word's first 0.1 s is speech.
  std::size_t speech_ok = 0, checked = 0;
  for (const TimedWord& w : s.timeline.words) {
    const auto h = static_cast<std::size_t>((w.start_s + 0.05) * 30);
    if (h >= mask.size()) continue;
    ++checked;
    speech_ok += mask[h] == 0;
  }
  EXPECT_GT(speech_ok, checked * 8 / 10);
  // Pure silence is silence.
  const std::vector<float> quiet(22050, 0.0f);
  const auto all = silence_mask(quiet, 22050, 15);
  for (auto v : all) EXPECT_EQ(v, 1);
  // A tone then silence: the first half speech, the second silence.
  std::vector<float> half(22050, 0.0f);
  for (std::size_t i = 0; i < 11025; ++i) half[i] = 0.3f * static_cast<float>(std::sin(0.1 * static_cast<double>(i)));
  const auto m = silence_mask(half, 22050, 15);
  EXPECT_EQ(m[3], 0);
  EXPECT_EQ(m[25], 1);
}

}  // namespace
}  // namespace zsm::synth
