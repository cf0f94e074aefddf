#include "pose/pose_resampling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pose/pats_skeleton.h"
#include "pose/pose_sequence.h"

namespace zsm {
namespace {

// Frames at the given times; joint j at x = 300 * time + j, y = -60 * time, confidence c(t).
PoseSequence linear_motion(const std::vector<double>& times) {
  PoseSequence s = make_pose_sequence(times.size());
  s.times = times;
  for (std::size_t t = 0; t < times.size(); ++t)
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      s.xy.at(t, pats_x_column(j)) = 300.0 * times[t] + j;
      s.xy.at(t, pats_y_column(j)) = -60.0 * times[t];
      s.confidence.at(t, pats_x_column(j)) = s.confidence.at(t, pats_y_column(j)) = 0.5 + 0.05 * static_cast<double>(t);
      s.known.at(t, j) = 1;
    }
  return s;
}

TEST(PoseResampling, NineFramesAt24FpsGiveSixFramesAt15FpsOnTheLine) {
  std::vector<double> times;
  for (int i = 0; i < 9; ++i) times.push_back(i / 24.0);
  const auto out = resample_pose_sequence(linear_motion(times), 15.0);
  ASSERT_EQ(out.frames(), 6u);  // t/15 <= 8/24 for t = 0..5
  for (std::size_t t = 0; t < 6; ++t) {
    const double time = static_cast<double>(t) / 15.0;
    EXPECT_NEAR(out.times[t], time, 1e-12);
    EXPECT_NEAR(out.xy.at(t, pats_x_column(7)), 300.0 * time + 7, 1e-9);
    EXPECT_NEAR(out.xy.at(t, pats_y_column(7)), -60.0 * time, 1e-9);
  }
  // t = 1 at 1/15 s lies between source frames 1 (1/24) and 2 (2/24), at weight 0.6.
  EXPECT_NEAR(out.confidence.at(1, pats_x_column(3)), 0.4 * 0.55 + 0.6 * 0.60, 1e-12);
}

TEST(PoseResampling, UsesTimestampsSoVariableRatesAndLateStartsWork) {
  const std::vector<double> times = {2.0, 2.03, 2.1, 2.25, 2.26, 2.4};
  const auto out = resample_pose_sequence(linear_motion(times), 15.0);
  ASSERT_EQ(out.frames(), 7u);
  for (std::size_t t = 0; t < out.frames(); ++t) {
    const double time = 2.0 + static_cast<double>(t) / 15.0;
    EXPECT_NEAR(out.xy.at(t, pats_x_column(0)), 300.0 * time, 1e-9) << t;
  }
}

TEST(PoseResampling, UnknownOrUndetectedEndsPropagate) {
  std::vector<double> times;
  for (int i = 0; i < 5; ++i) times.push_back(i / 10.0);
  auto src = linear_motion(times);
  src.known.at(1, 4) = 0;  // joint 4 unknown at 0.1 s
  src.confidence.at(3, pats_x_column(6)) = src.confidence.at(3, pats_y_column(6)) = 0;  // filled at 0.3 s
  const auto out = resample_pose_sequence(src, 15.0);
  ASSERT_EQ(out.frames(), 7u);
  EXPECT_EQ(out.known.at(1, 4), 0);   // 1/15 s: between 0.0 and 0.1
  EXPECT_EQ(out.known.at(2, 4), 0);   // 2/15 s: between 0.1 and 0.2
  EXPECT_EQ(out.known.at(3, 4), 1);   // 0.2 s exactly
  EXPECT_EQ(out.confidence.at(4, pats_x_column(6)), 0.0);  // 4/15 s: between 0.2 and 0.3
  EXPECT_GT(out.confidence.at(3, pats_x_column(6)), 0.0);
}

TEST(PoseResampling, FrameCount) {
  EXPECT_EQ(resampled_frame_count(0.0, 15.0), 1u);
  EXPECT_EQ(resampled_frame_count(1.0, 15.0), 16u);
  EXPECT_EQ(resampled_frame_count(8.0 / 24.0, 15.0), 6u);
  EXPECT_EQ(resample_pose_sequence(make_pose_sequence(0), 15.0).frames(), 0u);
}

TEST(PoseSequenceToPats, UnknownJointsSitOnTheNeckAndNecklessFramesAreZero) {
  PoseSequence s = make_pose_sequence(2);
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    s.xy.at(0, pats_x_column(j)) = 500 + j;
    s.xy.at(0, pats_y_column(j)) = 300 - j;
    s.confidence.at(0, pats_x_column(j)) = s.confidence.at(0, pats_y_column(j)) = 0.7;
    s.known.at(0, j) = 1;
    s.xy.at(1, pats_x_column(j)) = 400;
    s.known.at(1, j) = j == 0 ? 0 : 1;
  }
  s.known.at(0, 9) = 0;
  const auto p = pose_sequence_to_pats(s);
  EXPECT_DOUBLE_EQ(p.data.at(0, pats_x_column(0)), 500);
  EXPECT_DOUBLE_EQ(p.data.at(0, pats_x_column(3)), 3);
  EXPECT_DOUBLE_EQ(p.data.at(0, pats_y_column(3)), -3);
  EXPECT_DOUBLE_EQ(p.data.at(0, pats_x_column(9)), 0);
  EXPECT_DOUBLE_EQ(p.confidence.at(0, pats_x_column(9)), 0);
  EXPECT_DOUBLE_EQ(p.confidence.at(0, pats_y_column(3)), 0.7);
  for (std::size_t c = 0; c < 104; ++c) EXPECT_EQ(p.data.at(1, c), 0.0);
  // pose/normalize: |RShoulder - Neck| = |(1, -1)| scaled to 167.
  EXPECT_NEAR(std::hypot(p.normalize.at(0, pats_x_column(1)), p.normalize.at(0, pats_y_column(1))), 167.0, 1e-9);
}

}  // namespace
}  // namespace zsm
