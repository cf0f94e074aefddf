// The fader on a toy corpus whose speech and text carry the speaker (tests/model/toy_gesture_corpus.h
// with a speaker cue): without the adversary (lambda 0) h_content holds the speaker's style, with it
// (the shipped fader, "linear", here with fader_ridge 0.1) a probe finds much less there, at little
// cost to the poses. Seen (2026-12-21, motion_loss 0): R^2 0.998 at lambda 0 against 0.385 at
// lambda 1, dev L1 4.31 against 4.92; with the shipped ridge 1.0 only 0.886 in these 400 steps; the
// MLP discriminator ("confusion") left it at 0.999 (model/README.md, "Fader").
#include <gtest/gtest.h>

#include <cstdio>

#include "model/trainer.h"
#include "tests/model/toy_gesture_corpus.h"

namespace zsm {
namespace {

constexpr std::size_t kFrames = 256;
constexpr int kSteps = 400;

struct Trained {
  FaderProbeResult probe;
  double dev_l1 = 0, last_dis_r2 = 0;
};

Trained train_toy(double lambda_max) {
  set_torch_threads(1);
  std::vector<IntervalFeatures> train, dev;
  std::uint32_t seed = 1;
  for (const auto& s : testing::toy_styles()) {
    for (int k = 0; k < 5; ++k) train.push_back(testing::toy_interval(s, kFrames, seed++, "train", 1.f));
    for (int k = 0; k < 2; ++k) dev.push_back(testing::toy_interval(s, kFrames, 1000 + seed++, "dev", 1.f));
  }
  TrainerOptions o;
  o.config = testing::toy_config();
  EXPECT_EQ(o.config.fader_loss, ModelConfig::cpu().fader_loss);  // the shipped fader
  o.config.fader_ridge = 0.1;  // a quicker read-out than the shipped 1.0, for 400 steps (model/README.md)
  o.config.lambda_max = lambda_max;
  // The fader alone. With the shipped motion loss (velocity, acceleration and jerk) this toy's dev
  // L1 at lambda 1 is 1.5x lambda 0's (6.04 against 3.98), which the default corpus does not show
  // (28.91 against 28.07, model/README.md "Fader"); that interplay is measured there, not here.
  o.config.motion_loss = 0;
  o.seed = 5;
  Trainer trainer(o, std::move(train), std::move(dev));
  Trained t;
  for (int i = 0; i < kSteps; ++i) t.last_dis_r2 = trainer.step().dis_r2;
  t.probe = trainer.fader_probe();
  t.dev_l1 = trainer.dev_l1();
  std::printf("[fader toy] lambda %.2f, %d steps: probe R^2 from h_content %.3f, from h_style %.3f; dev L1 %.2f; last discriminator R^2 %.3f\n",
              lambda_max, kSteps, t.probe.r2_from_content, t.probe.r2_from_style, t.dev_l1, t.last_dis_r2);
  return t;
}

TEST(Fader, KeepsTheSpeakerCueOutOfContentWhereLambdaZeroDoesNot) {
  const Trained off = train_toy(0.0), on = train_toy(1.0);
  // The toy can fail this test: its content carries the speaker, so without the fader the probe finds it.
  EXPECT_GT(off.probe.r2_from_content, 0.5);
  EXPECT_LT(on.probe.r2_from_content, 0.5 * off.probe.r2_from_content);
  // The style path keeps the style, and the poses barely suffer.
  EXPECT_GT(on.probe.r2_from_style, 0.5);
  // Little cost to the poses (seen 1.14x); a fader that wrecked the generator would be far above.
  EXPECT_LT(on.dev_l1, 1.25 * off.dev_l1);
}

}  // namespace
}  // namespace zsm
