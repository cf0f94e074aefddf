#include "synth/figure_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace zsm::synth {
namespace {

double dist(const FigureJoints& j, int a, int b) {
  return std::hypot(j.x[static_cast<std::size_t>(a)] - j.x[static_cast<std::size_t>(b)],
                    j.y[static_cast<std::size_t>(a)] - j.y[static_cast<std::size_t>(b)]);
}

TEST(FigureKinematics, WristGoesWhereAskedWithinReach) {
  FigureFrame f;  // neck (640, 250), 80 px per unit, no tilt or turn
  f.wrist[0] = {1.3, 1.8};
  f.wrist[1] = {0.4, -0.6};
  const FigureJoints j = pose_figure(f);
  // The figure's right side is the image's left.
  EXPECT_NEAR(j.x[pats_joint::kRWrist], 640 - 1.3 * 80, 1e-9);
  EXPECT_NEAR(j.y[pats_joint::kRWrist], 250 + 1.8 * 80, 1e-9);
  EXPECT_NEAR(j.x[pats_joint::kLWrist], 640 + 0.4 * 80, 1e-9);
  EXPECT_NEAR(j.y[pats_joint::kLWrist], 250 - 0.6 * 80, 1e-9);
  EXPECT_LT(j.x[pats_joint::kRShoulder], 640);
  EXPECT_GT(j.x[pats_joint::kLShoulder], 640);
  EXPECT_LT(j.y[pats_joint::kNose], 250);
}

TEST(FigureKinematics, ArmsNeverStretchAndElbowsHangOutward) {
  FigureFrame f;
  for (double x = -0.5; x <= 3.5; x += 0.5)
    for (double y = -2.0; y <= 3.0; y += 0.5) {
      f.wrist[0] = {x, y};
      f.wrist[1] = {x, y};
      const FigureJoints j = pose_figure(f);
      for (int side = 0; side < 2; ++side) {
        const int s = side ? pats_joint::kLShoulder : pats_joint::kRShoulder;
        const int e = side ? pats_joint::kLElbow : pats_joint::kRElbow;
        const int w = side ? pats_joint::kLWrist : pats_joint::kRWrist;
        EXPECT_LE(dist(j, s, e), 1.3 * 80 + 1e-6);  // projected bones are at most their length
        EXPECT_LE(dist(j, s, w), 2.45 * 80 + 1e-6);
        for (std::size_t c = 0; c < j.x.size(); ++c) ASSERT_TRUE(std::isfinite(j.x[c]) && std::isfinite(j.y[c]));
      }
    }
  // A hand at the hip: the elbow is outside the shoulder-wrist line, not inside the body.
  f.wrist[0] = {1.2, 2.0};
  f.elbow_out = {1.0, 1.0};
  const FigureJoints j = pose_figure(f);
  EXPECT_LT(j.x[pats_joint::kRElbow], std::min(j.x[pats_joint::kRShoulder], j.x[pats_joint::kRWrist]));
}

TEST(FigureKinematics, CountingFingersAreLongerThanCurledOnes) {
  FigureFrame f;
  f.wrist[0] = {0.6, 0.5};
  f.hand[0].extension = {0.0, 1.0, 1.0, 0.0, 0.0};  // two: index and middle
  const FigureJoints j = pose_figure(f);
  const int root = pats_joint::kRHandRoot;
  auto finger_reach = [&](int finger) { return dist(j, root, root + 1 + 4 * finger + 3); };  // tip to root
  EXPECT_GT(finger_reach(1), 1.2 * finger_reach(3));
  EXPECT_GT(finger_reach(2), 1.2 * finger_reach(4));
  EXPECT_EQ(j.x[static_cast<std::size_t>(root)], j.x[pats_joint::kRWrist]);  // the hand root is the wrist
}

}  // namespace
}  // namespace zsm::synth
