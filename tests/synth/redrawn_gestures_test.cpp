#include "synth/redrawn_gestures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "pose/pose_normalization.h"
#include "synth/gesture_synthesis.h"

namespace zsm::synth {
namespace {

// Eight stressed beat words over 8 s, at a gesture rate where each is a coin flip.
ContentTimeline beats() {
  ContentTimeline c;
  c.content_seed = 11;
  c.frames = 120;
  for (int i = 0; i < 8; ++i) {
    TimedWord w;
    w.vocabulary_index = vocabulary_index("theory");
    w.word_class = WordClass::kNoun;
    w.start_s = 0.5 + i;
    w.end_s = 1.0 + i;
    w.energy = 0.8;
    w.stressed = true;
    c.words.push_back(w);
  }
  return c;
}

SpeakerStyle coin_flip_style() {
  SpeakerStyle s;
  s.gesture_rate = 0.5;
  return s;
}

double max_abs_difference(const Array2D<double>& a, const Array2D<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i) m = std::max(m, std::abs(a.values[i] - b.values[i]));
  return m;
}

// A redraw keeps the content and the style and changes only the draws: deterministic per k,
// different across k and from the interval's own draws, and the same size as the interval.
TEST(RedrawnGestures, ARedrawChangesTheDrawsOnly) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = coin_flip_style();
  const Array2D<double> own = normalize_pats_pose(synthesize_gestures(c, s).data);
  const Array2D<double> first = redrawn_pose(c, s, 1), again = redrawn_pose(c, s, 1), second = redrawn_pose(c, s, 2);
  ASSERT_EQ(first.rows, own.rows);
  ASSERT_EQ(first.cols, own.cols);
  EXPECT_EQ(first.values, again.values);
  EXPECT_GT(max_abs_difference(first, second), 5.0);  // px: strokes that one draw has and the other lacks
  EXPECT_GT(max_abs_difference(first, own), 5.0);
}

// The median is taken per entry: with 5 redraws, at most 2 of them lie strictly below it and at
// most 2 strictly above, and it is one of them; with 1 redraw it is that redraw.
TEST(RedrawnGestures, TheMedianIsPerEntryOverTheRedraws) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = coin_flip_style();
  EXPECT_EQ(median_of_redraws(c, s, 1).values, redrawn_pose(c, s, 1).values);
  const Array2D<double> median = median_of_redraws(c, s, 5);
  std::vector<Array2D<double>> draws;
  for (std::uint64_t k = 1; k <= 5; ++k) draws.push_back(redrawn_pose(c, s, k));
  for (std::size_t i = 0; i < median.values.size(); ++i) {
    int below = 0, above = 0, equal = 0;
    for (const auto& d : draws) {
      below += d.values[i] < median.values[i];
      above += d.values[i] > median.values[i];
      equal += d.values[i] == median.values[i];
    }
    ASSERT_LE(below, 2) << "entry " << i;
    ASSERT_LE(above, 2) << "entry " << i;
    ASSERT_GE(equal, 1) << "entry " << i;
  }
  EXPECT_THROW(median_of_redraws(c, s, 0), Error);
}

// What the floor rests on: against redraws it has not seen, the median of 15 redraws is closer in
// L1 than a single redraw is.
TEST(RedrawnGestures, TheMedianIsCloserToUnseenRedrawsThanOneRedraw) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = coin_flip_style();
  const Array2D<double> median = median_of_redraws(c, s, 15), one = redrawn_pose(c, s, 1);
  double median_l1 = 0, one_l1 = 0;
  for (std::uint64_t k = 101; k <= 120; ++k) {
    const Array2D<double> held_out = redrawn_pose(c, s, k);
    for (std::size_t i = 0; i < held_out.values.size(); ++i) {
      median_l1 += std::abs(median.values[i] - held_out.values[i]);
      one_l1 += std::abs(one.values[i] - held_out.values[i]);
    }
  }
  EXPECT_LT(median_l1, 0.9 * one_l1);
}

}  // namespace
}  // namespace zsm::synth
