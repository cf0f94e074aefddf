// Whole-interval windowing (model/interval_synthesis.h) without a model: where the windows start,
// their weights, how they blend, how the inputs are padded.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "model/interval_synthesis.h"

namespace zsm {
namespace {

SynthesisWindowing w64() { return default_windowing(64); }

TEST(SynthesisWindowing, DefaultsAreAQuarterWarmUpAndCrossFadeAndHalfHop) {
  const auto w = w64();
  EXPECT_EQ(w.warmup, 16u);
  EXPECT_EQ(w.crossfade, 16u);
  EXPECT_EQ(w.hop(), 32u);
  SynthesisWindowing bad = w;
  bad.crossfade = 30;  // warm-up + 2 x cross-fade > 64
  EXPECT_THROW(bad.validate(), Error);
  bad.crossfade = 0;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(SynthesisWindowing, StartsCoverTheIntervalWithTheLastWindowAlignedToTheEnd) {
  const auto w = w64();
  EXPECT_TRUE(synthesis_window_starts(0, w).empty());
  EXPECT_EQ(synthesis_window_starts(10, w), (std::vector<std::size_t>{0}));
  EXPECT_EQ(synthesis_window_starts(64, w), (std::vector<std::size_t>{0}));
  EXPECT_EQ(synthesis_window_starts(65, w), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(synthesis_window_starts(96, w), (std::vector<std::size_t>{0, 32}));
  EXPECT_EQ(synthesis_window_starts(100, w), (std::vector<std::size_t>{0, 32, 36}));
  const auto starts = synthesis_window_starts(900, w);
  EXPECT_EQ(starts.front(), 0u);
  EXPECT_EQ(starts.back(), 900u - 64u);
  for (std::size_t k = 1; k < starts.size(); ++k) EXPECT_LE(starts[k] - starts[k - 1], w.hop());
}

TEST(SynthesisWindowing, LaterWindowsGiveNoWeightToTheirWarmUpAndRegularFadesSumToOne) {
  const auto w = w64();
  for (std::size_t i = 0; i < w.warmup; ++i) {
    EXPECT_EQ(synthesis_window_weight(i, 1, 3, w), 0.0);
    EXPECT_EQ(synthesis_window_weight(i, 0, 3, w), 1.0);  // the first window has no earlier context to wait for
  }
  // Window k's fade-in lies on window k-1's fade-out at the regular hop: the weights sum to 1.
  for (std::size_t i = w.warmup; i < w.warmup + w.crossfade; ++i) {
    const double in = synthesis_window_weight(i, 1, 3, w), out = synthesis_window_weight(i + w.hop(), 0, 3, w);
    EXPECT_GT(in, 0.0);
    EXPECT_LT(in, 1.0);
    EXPECT_NEAR(in + out, 1.0, 1e-12);
  }
  EXPECT_EQ(synthesis_window_weight(63, 2, 3, w), 1.0);  // the last window does not fade out
}

// Windows that agree with one signal f(t) give f back exactly, at any length (end-aligned tail too).
TEST(SynthesisWindowing, BlendOfConsistentWindowsIsTheSignal) {
  const auto w = w64();
  for (std::size_t frames : {20u, 64u, 65u, 100u, 257u}) {
    const auto starts = synthesis_window_starts(frames, w);
    std::vector<Array2D<float>> windows;
    for (std::size_t s : starts) {
      Array2D<float> g(64, 2);
      for (std::size_t i = 0; i < 64; ++i) {
        g.at(i, 0) = static_cast<float>(s + i);
        g.at(i, 1) = std::sin(0.1f * static_cast<float>(s + i));
      }
      windows.push_back(g);
    }
    const auto out = blend_synthesis_windows(windows, starts, frames, w);
    ASSERT_EQ(out.rows, frames);
    for (std::size_t t = 0; t < frames; ++t) {
      EXPECT_NEAR(out.at(t, 0), static_cast<float>(t), 1e-3) << frames << " frames, t " << t;
      EXPECT_NEAR(out.at(t, 1), std::sin(0.1f * static_cast<float>(t)), 1e-5);
    }
  }
}

// Windows that disagree (each a different constant) are blended without a jump: the largest
// frame-to-frame step is a fraction of the disagreement (a hard cut would be all of it), and the
// warm-up frames of a later window never show.
TEST(SynthesisWindowing, DisagreeingWindowsBlendWithoutJumps) {
  const auto w = w64();
  const std::size_t frames = 200;
  const auto starts = synthesis_window_starts(frames, w);
  std::vector<Array2D<float>> windows;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    Array2D<float> g(64, 1, static_cast<float>(k % 2 == 0 ? 0 : 10));
    if (k > 0)
      for (std::size_t i = 0; i < w.warmup; ++i) g.at(i, 0) = 1000;  // garbage that must not show
    windows.push_back(g);
  }
  const auto out = blend_synthesis_windows(windows, starts, frames, w);
  double max_step = 0;
  for (std::size_t t = 0; t < frames; ++t) {
    EXPECT_LE(out.at(t, 0), 10.0f + 1e-4f);
    if (t > 0) max_step = std::max(max_step, std::abs(static_cast<double>(out.at(t, 0) - out.at(t - 1, 0))));
  }
  EXPECT_LT(max_step, 10.0 * 0.12);  // raised cosine over 16 frames: at most pi/32 of the step per frame
}

TEST(SynthesisWindowing, WindowInputsHoldTheLastFrameAndCarryNoPose) {
  IntervalFeatures f;
  f.path = "x.h5";
  f.text = Array2D<float>(5, 2);
  f.mel = Array2D<float>(5, 3);
  f.pose = Array2D<float>(5, 4, 7.f);
  for (std::size_t t = 0; t < 5; ++t) {
    f.text.at(t, 0) = static_cast<float>(t);
    f.mel.at(t, 2) = static_cast<float>(10 * t);
  }
  const auto in = synthesis_window_input(f, 2, 8, 4);
  ASSERT_EQ(in.frames(), 8u);
  ASSERT_EQ(in.text.rows, 8u);
  EXPECT_EQ(in.text.at(0, 0), 2.f);
  EXPECT_EQ(in.text.at(2, 0), 4.f);
  EXPECT_EQ(in.text.at(7, 0), 4.f);  // held
  EXPECT_EQ(in.mel.at(7, 2), 40.f);
  for (float v : in.pose.values) EXPECT_EQ(v, 0.f);  // the source's pose never reaches the model
}

TEST(SynthesisWindowing, ShortIntervalIsCutBackToItsFrames) {
  const auto w = w64();
  Array2D<float> g(64, 1);
  for (std::size_t i = 0; i < 64; ++i) g.at(i, 0) = static_cast<float>(i);
  const auto out = blend_synthesis_windows({g}, {0}, 20, w);
  ASSERT_EQ(out.rows, 20u);
  EXPECT_EQ(out.at(19, 0), 19.f);
}

}  // namespace
}  // namespace zsm
