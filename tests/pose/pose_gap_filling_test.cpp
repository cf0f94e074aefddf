#include "pose/pose_gap_filling.h"

#include <gtest/gtest.h>

#include "pose/pats_skeleton.h"

namespace zsm {
namespace {

// n frames at 25 fps; joint j known with x = 10 * t + j, y = 2 * t, confidence 0.9.
PoseSequence ramp(std::size_t n) {
  PoseSequence s = make_pose_sequence(n);
  for (std::size_t t = 0; t < n; ++t) {
    s.times[t] = static_cast<double>(t) / 25.0;
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      s.xy.at(t, pats_x_column(j)) = 10.0 * static_cast<double>(t) + j;
      s.xy.at(t, pats_y_column(j)) = 2.0 * static_cast<double>(t);
      s.confidence.at(t, pats_x_column(j)) = s.confidence.at(t, pats_y_column(j)) = 0.9;
      s.known.at(t, j) = 1;
    }
  }
  return s;
}

void lose_frame(PoseSequence& s, std::size_t t) {
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    s.known.at(t, j) = 0;
    s.xy.at(t, pats_x_column(j)) = s.xy.at(t, pats_y_column(j)) = 0;
    s.confidence.at(t, pats_x_column(j)) = s.confidence.at(t, pats_y_column(j)) = 0;
  }
}

TEST(PoseGapFilling, ShortMissingRunIsInterpolatedWithConfidenceZeroAndCounted) {
  PoseSequence s = ramp(10);
  lose_frame(s, 3);
  lose_frame(s, 4);
  s.known.at(7, 5) = 0;  // one joint lost in one frame
  s.xy.at(7, pats_x_column(5)) = 0;
  const auto report = fill_pose_gaps(s);
  EXPECT_EQ(report.frames_filled, 2u);
  EXPECT_EQ(report.joints_filled, 2u * 52u + 1u);
  EXPECT_NEAR(s.xy.at(3, pats_x_column(6)), 36.0, 1e-9);
  EXPECT_NEAR(s.xy.at(4, pats_y_column(6)), 8.0, 1e-9);
  EXPECT_NEAR(s.xy.at(7, pats_x_column(5)), 75.0, 1e-9);
  EXPECT_EQ(s.confidence.at(3, pats_x_column(6)), 0.0);
  EXPECT_EQ(s.known.at(3, 6), 1);
  EXPECT_EQ(s.confidence.at(2, pats_x_column(6)), 0.9);
}

TEST(PoseGapFilling, LongRunsAndRunsAtTheEdgesStayUnknown) {
  PoseSequence s = ramp(40);
  for (std::size_t t = 5; t < 25; ++t) lose_frame(s, t);  // 0.84 s between known frames
  lose_frame(s, 0);
  lose_frame(s, 39);
  const auto report = fill_pose_gaps(s, GapFillOptions{0.5});
  EXPECT_EQ(report.frames_filled, 0u);
  EXPECT_EQ(report.joints_filled, 0u);
  EXPECT_EQ(s.known.at(10, 0), 0);
  EXPECT_EQ(s.known.at(0, 0), 0);
  EXPECT_EQ(s.known.at(39, 0), 0);
  const auto wide = fill_pose_gaps(s, GapFillOptions{1.0});
  EXPECT_EQ(wide.frames_filled, 20u);
  EXPECT_NEAR(s.xy.at(10, pats_x_column(0)), 100.0, 1e-9);
}

}  // namespace
}  // namespace zsm
