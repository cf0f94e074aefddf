#include "synth/redrawn_gestures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "pose/pats_skeleton.h"
#include "pose/pose_normalization.h"
#include "synth/gesture_synthesis.h"

namespace zsm::synth {
namespace {

// Eight stressed beat words over 8 s, `shift` seconds later than at 0.
ContentTimeline beats(double shift = 0) {
  ContentTimeline c;
  c.content_seed = 11;
  c.frames = 135;
  for (int i = 0; i < 8; ++i) {
    TimedWord w;
    w.vocabulary_index = vocabulary_index("theory");
    w.word_class = WordClass::kNoun;
    w.start_s = 0.5 + i + shift;
    w.end_s = 1.0 + i + shift;
    w.energy = 0.8;
    w.stressed = true;
    c.words.push_back(w);
  }
  return c;
}

SpeakerStyle style_with_rate(double gesture_rate) {
  SpeakerStyle s;
  s.gesture_rate = gesture_rate;
  return s;
}

std::vector<Array2D<double>> redraws(const ContentTimeline& c, const SpeakerStyle& s, int n, std::uint64_t first = 1) {
  std::vector<Array2D<double>> out;
  for (int k = 0; k < n; ++k) out.push_back(redrawn_pose(c, s, first + static_cast<std::uint64_t>(k)));
  return out;
}

double l1(const Array2D<double>& a, const Array2D<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i) sum += std::abs(a.values[i] - b.values[i]);
  return sum / static_cast<double>(a.values.size());
}

// Deterministic per k, different across k and from the interval's own draws, the interval's size.
TEST(RedrawnGestures, EachRedrawIsItsOwnDeterministicDraw) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = style_with_rate(0.5);
  const Array2D<double> own = normalize_pats_pose(synthesize_gestures(c, s).data);
  const Array2D<double> first = redrawn_pose(c, s, 1), second = redrawn_pose(c, s, 2);
  ASSERT_EQ(first.rows, own.rows);
  ASSERT_EQ(first.cols, own.cols);
  EXPECT_EQ(first.values, redrawn_pose(c, s, 1).values);
  EXPECT_NE(first.values, second.values);
  EXPECT_NE(first.values, own.values);
  EXPECT_NE(redrawn_pose(c, s, 0).values, own.values);
}

// A redraw keeps the words and the style: the median of redraws is closer to the interval's own
// gestures than the median of redraws of the same words half a second later, or of redraws in a
// style with other amplitude and rest posture. The gesture rate is high, so that the strokes are
// in the median.
TEST(RedrawnGestures, RedrawsKeepTheWordsAndTheStyle) {
  const ContentTimeline c = beats();
  SpeakerStyle s = style_with_rate(0.9);
  s.amplitude = 0.7;
  s.rest_height = 0.0;
  SpeakerStyle other = s;
  other.amplitude = 1.8;
  other.rest_height = 1.0;
  const Array2D<double> own = normalize_pats_pose(synthesize_gestures(c, s).data);
  const double kept = l1(per_entry_median(redraws(c, s, 15)), own);
  EXPECT_LT(kept, 0.8 * l1(per_entry_median(redraws(beats(0.5), s, 15)), own));
  EXPECT_LT(kept, 0.8 * l1(per_entry_median(redraws(c, other, 15)), own));
  // And the strokes are the style's: at gesture rate 0 the wrists hardly move.
  const auto wrist_speed = [](const Array2D<double>& p) {
    double sum = 0;
    for (std::size_t t = 1; t < p.rows; ++t)
      for (int j : {pats_joint::kRWrist, pats_joint::kLWrist})
        for (int k : {pats_x_column(j), pats_y_column(j)})
          sum += std::abs(p.at(t, static_cast<std::size_t>(k)) - p.at(t - 1, static_cast<std::size_t>(k)));
    return sum;
  };
  SpeakerStyle calm = s;  // no pose noise and no sway, so that the strokes are all that moves
  calm.noise = 0.0;
  calm.sway_amplitude = 0.0;
  SpeakerStyle still = calm;
  still.gesture_rate = 0.0;
  EXPECT_GT(wrist_speed(redrawn_pose(c, calm, 1)), 5 * wrist_speed(redrawn_pose(c, still, 1)));
}

// Per entry: with 5 poses at most 2 lie strictly below the median and 2 strictly above; with 4,
// the upper middle value (at most 2 below, 1 above); the median is one of the values; with 1 pose
// it is that pose.
TEST(RedrawnGestures, TheMedianIsPerEntry) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = style_with_rate(0.5);
  const auto one = redraws(c, s, 1);
  EXPECT_EQ(per_entry_median(one).values, one[0].values);
  for (int n : {4, 5}) {
    const auto poses = redraws(c, s, n);
    const Array2D<double> median = per_entry_median(poses);
    for (std::size_t i = 0; i < median.values.size(); ++i) {
      int below = 0, above = 0, equal = 0;
      for (const auto& d : poses) {
        below += d.values[i] < median.values[i];
        above += d.values[i] > median.values[i];
        equal += d.values[i] == median.values[i];
      }
      ASSERT_LE(below, 2) << n << " poses, entry " << i;
      ASSERT_LE(above, n == 4 ? 1 : 2) << n << " poses, entry " << i;
      ASSERT_GE(equal, 1) << n << " poses, entry " << i;
    }
  }
  EXPECT_THROW(per_entry_median({}), Error);
  EXPECT_THROW(per_entry_median({Array2D<double>(2, 3), Array2D<double>(3, 3)}), Error);
}

// What the floor rests on: against redraws it has not seen, the median of 15 redraws is closer in
// L1 than a single redraw is.
TEST(RedrawnGestures, TheMedianIsCloserToUnseenRedrawsThanOneRedraw) {
  const ContentTimeline c = beats();
  const SpeakerStyle s = style_with_rate(0.5);
  const Array2D<double> median = per_entry_median(redraws(c, s, 15)), one = redrawn_pose(c, s, 1);
  double median_l1 = 0, one_l1 = 0;
  for (const auto& held_out : redraws(c, s, 20, 101)) {
    median_l1 += l1(median, held_out);
    one_l1 += l1(one, held_out);
  }
  EXPECT_LT(median_l1, 0.9 * one_l1);
}

}  // namespace
}  // namespace zsm::synth
