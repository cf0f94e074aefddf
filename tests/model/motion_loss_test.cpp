// The motion loss (config motion_loss, model/README.md "Motion") on a toy corpus whose strokes
// start a random 0-9 frames after their word onsets (tests/model/toy_gesture_corpus.h, onsets
// jittered): the content says which stroke and roughly when, never its exact phase. Pose L1 alone
// then predicts the smeared average of the possible phases, which moves far less than any one of
// them; with the motion loss the model moves more, closer to the data's, at a small cost in L1.
// (Seen 2026-12-21: 0.22x the data's motion without, 0.41x with. 2026-12-24, with the hand-written
// pose LSTM and the [CLS]-only last speech layer, which round differently: 0.36x and 0.48x at
// seed 3, the test's, a ratio of 1.35x, the lowest of seeds 1-6 (the others 1.36-1.58x), so the
// test asks for 1.25x, below that spread. This toy's jerk is no guide to the real corpus', so it is printed,
// not checked.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "model/trainer.h"
#include "tests/model/toy_gesture_corpus.h"

namespace zsm {
namespace {

constexpr std::size_t kFrames = 256;
constexpr int kSteps = 300;

IntervalFeatures jittered_interval(const testing::ToyStyle& style, std::uint32_t seed, const std::string& split) {
  IntervalFeatures f = testing::toy_interval(style, kFrames, seed, split);
  testing::ToyContent late = testing::toy_content(kFrames, seed);  // the content the text and mel show
  std::mt19937 rng(seed * 31u + 7);
  std::uniform_int_distribution<int> delay(0, 9);
  for (int& onset : late.onsets) onset += delay(rng);
  f.pose = testing::toy_pose(late, kFrames, style);
  return f;
}

struct Trained {
  double dev_l1 = 0, motion_ratio = 0, jerk_ratio = 0;
};

Trained train_toy(double motion_loss) {
  set_torch_threads(1);
  std::vector<IntervalFeatures> train, dev;
  std::uint32_t seed = 1;
  for (const auto& s : testing::toy_styles()) {
    for (int k = 0; k < 5; ++k) train.push_back(jittered_interval(s, seed++, "train"));
    for (int k = 0; k < 2; ++k) dev.push_back(jittered_interval(s, 1000 + seed++, "dev"));
  }
  TrainerOptions o;
  o.config = testing::toy_config();
  o.config.motion_loss = motion_loss;
  o.seed = 3;
  Trainer trainer(o, std::move(train), std::move(dev));
  for (int i = 0; i < kSteps; ++i) trainer.step();
  Trained t;
  t.dev_l1 = trainer.dev_l1();
  t.motion_ratio = trainer.dev_motion_ratio();
  t.jerk_ratio = trainer.dev_jerk_ratio();
  std::printf("[motion toy] motion_loss %.1f, %d steps: dev L1 %.2f, dev motion %.3fx the data's, jerk %.3fx\n", motion_loss,
              kSteps, t.dev_l1, t.motion_ratio, t.jerk_ratio);
  return t;
}

TEST(MotionLoss, MakesAModelThatCannotKnowThePhaseMoveAsMuchAsTheData) {
  const Trained off = train_toy(0.0), on = train_toy(1.0);
  // The toy can fail this test: without the motion loss, the unknown phase makes the model move less.
  EXPECT_LT(off.motion_ratio, 0.75);
  EXPECT_GT(on.motion_ratio, 1.25 * off.motion_ratio);
  EXPECT_LT(std::abs(on.motion_ratio - 1.0), std::abs(off.motion_ratio - 1.0));
  EXPECT_LT(on.dev_l1, 1.3 * off.dev_l1);
}

}  // namespace
}  // namespace zsm
