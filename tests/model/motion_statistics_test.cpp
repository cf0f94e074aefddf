// What the motion loss matches (model/motion_statistics.h), on sequences whose figures are known:
// a steady drift and a frame-to-frame alternation, which the frame differences cannot tell apart
// by size and the longer-lag displacements can.
#include "model/motion_statistics.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

// (1, 17, 2): column 0 drifts by 0.5 per frame, column 1 alternates between +1 and -1.
torch::Tensor drift_and_jitter() {
  torch::Tensor x = torch::zeros({1, 17, 2});
  for (int t = 0; t < 17; ++t) {
    x[0][t][0] = 0.5 * t;
    x[0][t][1] = t % 2 == 0 ? 1.0 : -1.0;
  }
  return x;
}

TEST(MotionStatistics, FrameDifferencesThenLagDisplacementsPerColumn) {
  const torch::Tensor m = motion_per_segment(drift_and_jitter(), 3, 3);
  ASSERT_EQ(m.sizes(), (std::vector<std::int64_t>{1, 12}));  // (3 orders + 3 lags) x 2 columns
  const auto v = [&](int statistic, int column) { return m[0][2 * statistic + column].item<double>(); };
  // Velocity, acceleration, jerk: the drift 0.5, 0, 0; the alternation 2, 4, 8.
  EXPECT_NEAR(v(0, 0), 0.5, 1e-6);
  EXPECT_NEAR(v(1, 0), 0.0, 1e-6);
  EXPECT_NEAR(v(2, 0), 0.0, 1e-6);
  EXPECT_NEAR(v(0, 1), 2.0, 1e-6);
  EXPECT_NEAR(v(1, 1), 4.0, 1e-6);
  EXPECT_NEAR(v(2, 1), 8.0, 1e-6);
  // Lags 2, 4, 8: the drift still moves 0.5 per frame; the alternation goes nowhere.
  for (int l = 3; l < 6; ++l) {
    EXPECT_NEAR(v(l, 0), 0.5, 1e-6) << l;
    EXPECT_NEAR(v(l, 1), 0.0, 1e-6) << l;
  }
}

TEST(MotionStatistics, WithoutLagsOnlyTheFrameDifferences) {
  const torch::Tensor m = motion_per_segment(drift_and_jitter(), 2);
  ASSERT_EQ(m.sizes(), (std::vector<std::int64_t>{1, 4}));
  EXPECT_NEAR(m[0][0].item<double>(), 0.5, 1e-6);
  EXPECT_NEAR(m[0][3].item<double>(), 4.0, 1e-6);
  EXPECT_EQ(frame_differences(drift_and_jitter()).size(1), 16);
}

}  // namespace
}  // namespace zsm
