// Sanity of the synthetic corpus' gestures, measured with the evaluation's own metrics, so that
// the benchmark can tell models apart: style differences show in the metrics, content changes
// the poses, and a counterfactual in the source's own style is the source exactly.
#include "synth/gesture_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/behaviour_metrics.h"
#include "pose/pats_skeleton.h"
#include "pose/pose_normalization.h"
#include "synth/spoken_interval.h"

namespace zsm::synth {
namespace {

SpeakerStyle base_style() {
  SpeakerStyle s;
  s.name = "syn_test";
  s.amplitude = 0.8;
  s.stroke_duration = 0.35;
  s.gesture_rate = 0.6;
  s.rest_height = 0.1;
  s.elbow_out = 0.5;
  s.sway_amplitude = 3;
  s.noise = 0.8;
  return s;
}

BehaviourMetrics metrics_of(const SynthesizedPose& p) {
  return compute_behaviour_metrics(normalize_pats_pose(p.data), default_model_joints());
}

class GestureSynthesis : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    content_a_ = new SpokenInterval(speak_interval(11, base_style(), 10.0));
    content_b_ = new SpokenInterval(speak_interval(12, base_style(), 10.0));
  }
  static void TearDownTestSuite() {
    delete content_a_;
    delete content_b_;
  }
  static SpokenInterval* content_a_;
  static SpokenInterval* content_b_;
};
SpokenInterval* GestureSynthesis::content_a_ = nullptr;
SpokenInterval* GestureSynthesis::content_b_ = nullptr;

TEST_F(GestureSynthesis, PatsShapesAndConventions) {
  const SynthesizedPose p = synthesize_gestures(content_a_->timeline, base_style());
  ASSERT_EQ(p.data.rows, content_a_->timeline.frames);
  ASSERT_EQ(p.data.cols, 104u);
  ASSERT_EQ(p.confidence.rows, p.data.rows);
  for (std::size_t t = 0; t < p.data.rows; ++t) {
    // Joint 0 holds the neck's absolute position inside the image; the others are relative.
    EXPECT_GT(p.data.at(t, 0), 0);
    EXPECT_LT(p.data.at(t, 0), kFigureImageWidth);
    EXPECT_GT(p.data.at(t, 52), 0);
    EXPECT_LT(p.data.at(t, 52), kFigureImageHeight);
    // The right shoulder is on the image's left of the neck, at about one body unit.
    EXPECT_LT(p.data.at(t, pats_x_column(pats_joint::kRShoulder)), -40);
    // Fingers follow the wrists: every right-hand joint within a hand's length of the right wrist.
    const double wx = p.data.at(t, pats_x_column(pats_joint::kRWrist)), wy = p.data.at(t, pats_y_column(pats_joint::kRWrist));
    for (int j = pats_joint::kRHandRoot; j < kPatsSkeletonJoints; ++j)
      EXPECT_LT(std::hypot(p.data.at(t, pats_x_column(j)) - wx, p.data.at(t, pats_y_column(j)) - wy), 80.0);
    for (std::size_t c = 0; c < 104; ++c) ASSERT_TRUE(std::isfinite(p.data.at(t, c)));
  }
}

TEST_F(GestureSynthesis, DoubleAmplitudeShowsInWristVelocityAndBoundingBox) {
  SpeakerStyle small = base_style(), large = base_style();
  large.amplitude = 2 * small.amplitude;
  for (const SpokenInterval* content : {content_a_, content_b_}) {
    const BehaviourMetrics a = metrics_of(synthesize_gestures(content->timeline, small));
    const BehaviourMetrics b = metrics_of(synthesize_gestures(content->timeline, large));
    EXPECT_GT(b.wrist_velocity, 1.4 * a.wrist_velocity);  // measured 1.59 and 1.77 on these contents
    EXPECT_GT(b.bbox_perimeter, 1.04 * a.bbox_perimeter);  // measured 1.08 and 1.09
  }
}

TEST_F(GestureSynthesis, StrokeDurationShowsInJerk) {
  SpeakerStyle quick = base_style(), slow = base_style();
  quick.stroke_duration = 0.2;
  slow.stroke_duration = 0.5;
  const BehaviourMetrics q = metrics_of(synthesize_gestures(content_a_->timeline, quick));
  const BehaviourMetrics s = metrics_of(synthesize_gestures(content_a_->timeline, slow));
  EXPECT_GT(q.wrist_jerk, 1.5 * s.wrist_jerk);
}

TEST_F(GestureSynthesis, SameSpeakerOnTwoContentsDiffers) {
  const SynthesizedPose a = synthesize_gestures(content_a_->timeline, base_style());
  const SynthesizedPose b = synthesize_gestures(content_b_->timeline, base_style());
  const std::size_t T = std::min(a.data.rows, b.data.rows);
  double diff = 0;
  for (std::size_t t = 0; t < T; ++t) diff += std::abs(a.data.at(t, pats_x_column(3)) - b.data.at(t, pats_x_column(3))) +
                                              std::abs(a.data.at(t, pats_y_column(3)) - b.data.at(t, pats_y_column(3)));
  EXPECT_GT(diff / static_cast<double>(T), 5.0);  // pixels per frame, right wrist
}

// What makes the corpus's counterfactuals exact: a pose depends on its timeline and style alone,
// not on what was synthesized before it (here another style of the same content, which differs).
TEST_F(GestureSynthesis, TheSameTimelineAndStyleGiveTheSamePoseWhateverCameBefore) {
  const SynthesizedPose a = synthesize_gestures(content_a_->timeline, base_style());
  SpeakerStyle other = base_style();
  other.amplitude = 1.7;
  other.dominant_hand = DominantHand::kLeft;
  const SynthesizedPose b = synthesize_gestures(content_a_->timeline, other);
  const SynthesizedPose back = synthesize_gestures(content_a_->timeline, base_style());
  EXPECT_EQ(back.data.values, a.data.values);
  EXPECT_EQ(back.confidence.values, a.confidence.values);
  EXPECT_NE(b.data.values, a.data.values);
  EXPECT_EQ(b.data.rows, a.data.rows);
}

// Content drives timing: one "wide" word at 3 s in an otherwise silent 8 s interval.
TEST(GestureTiming, StrokesFollowTheWords) {
  ContentTimeline c;
  c.content_seed = 5;
  c.frames = 120;
  TimedWord w;
  w.vocabulary_index = vocabulary_index("wide");
  w.word_class = WordClass::kWide;
  w.start_s = 3.0;
  w.end_s = 3.5;
  w.energy = 1.0;
  w.stressed = true;
  c.words = {w};
  SpeakerStyle style = base_style();
  style.gesture_rate = 1.0;  // shaped words then always gesture
  const SynthesizedPose p = synthesize_gestures(c, style);
  auto wrist_speed = [&](std::size_t from, std::size_t to) {
    double s = 0;
    for (std::size_t t = from; t + 1 < to; ++t)
      s += std::hypot(p.data.at(t + 1, pats_x_column(3)) - p.data.at(t, pats_x_column(3)),
                      p.data.at(t + 1, pats_y_column(3)) - p.data.at(t, pats_y_column(3)));
    return s / static_cast<double>(to - from - 1);
  };
  const double before = wrist_speed(0, 35), during = wrist_speed(38, 70), after = wrist_speed(85, 120);
  EXPECT_GT(during, 5 * before);
  EXPECT_GT(during, 5 * after);
  // Both arms spread: the wrists are far apart at the stroke's hold.
  const std::size_t hold = 50;
  EXPECT_GT(p.data.at(hold, pats_x_column(6)) - p.data.at(hold, pats_x_column(3)),
            1.5 * (p.data.at(10, pats_x_column(6)) - p.data.at(10, pats_x_column(3))));
}

TEST(GestureTiming, UpRaisesAHandAboveTheShoulders) {
  ContentTimeline c;
  c.content_seed = 9;
  c.frames = 60;
  TimedWord w;
  w.vocabulary_index = vocabulary_index("high");
  w.word_class = WordClass::kUp;
  w.start_s = 1.0;
  w.end_s = 1.6;
  w.energy = 0.8;
  w.stressed = true;
  c.words = {w};
  SpeakerStyle style = base_style();
  style.gesture_rate = 1.0;
  style.dominant_hand = DominantHand::kLeft;
  const SynthesizedPose p = synthesize_gestures(c, style);
  // Relative to the neck, y grows downward: a wrist goes above the shoulders.
  double highest = 1e9;
  for (std::size_t t = 15; t < 35; ++t)
    for (int wrist : {pats_joint::kLWrist, pats_joint::kRWrist}) highest = std::min(highest, p.data.at(t, pats_y_column(wrist)));
  EXPECT_LT(highest, p.data.at(20, pats_y_column(pats_joint::kLShoulder)));
  EXPECT_GT(p.data.at(2, pats_y_column(pats_joint::kLWrist)), 100);  // at rest the hands hang low
}

}  // namespace
}  // namespace zsm::synth
