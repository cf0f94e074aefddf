#include "pose/pose_normalization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pose/pats_skeleton.h"

namespace zsm {
namespace {

TEST(PoseNormalization, ScalesRelativeJointsToShoulderWidth167AndKeepsNeck) {
  Array2D<double> pose(2, 104, 0.0);
  pose.at(0, 0) = 600; pose.at(0, 52) = 300;                 // absolute neck
  pose.at(0, pats_x_column(1)) = -30; pose.at(0, pats_y_column(1)) = 40;  // |RShoulder| = 50
  pose.at(0, pats_x_column(3)) = 10;
  pose.at(1, pats_x_column(3)) = 5;  // frame 1: shoulder not detected -> frame 0's factor
  const auto norm = normalize_pats_pose(pose);
  EXPECT_DOUBLE_EQ(norm.at(0, 0), 600);
  EXPECT_DOUBLE_EQ(norm.at(0, 52), 300);
  EXPECT_NEAR(std::hypot(norm.at(0, pats_x_column(1)), norm.at(0, pats_y_column(1))), 167.0, 1e-9);
  EXPECT_NEAR(norm.at(0, pats_x_column(3)), 10 * 167.0 / 50.0, 1e-9);
  EXPECT_NEAR(norm.at(1, pats_x_column(3)), 5 * 167.0 / 50.0, 1e-9);
}

// A speaker whose right shoulder no frame shows (filmed from the side, cut at the picture's edge):
// the left shoulder's length stands in; with neither, the factor is 1, and the source says so.
TEST(PoseNormalization, TheLeftShoulderStandsInWhenNoFrameHasARightOne) {
  Array2D<double> pose(2, 104, 0.0);
  pose.at(0, 0) = 600;
  pose.at(0, 52) = 300;
  pose.at(0, pats_x_column(pats_joint::kLShoulder)) = 30;
  pose.at(0, pats_y_column(pats_joint::kLShoulder)) = 40;  // |LShoulder| = 50
  pose.at(1, pats_x_column(3)) = 5;
  EXPECT_EQ(pats_shoulder_scale_source(pose), ShoulderScaleSource::kLeft);
  const auto norm = normalize_pats_pose(pose);
  EXPECT_NEAR(norm.at(1, pats_x_column(3)), 5 * 167.0 / 50.0, 1e-9);  // frame 1 from frame 0's factor
  EXPECT_DOUBLE_EQ(norm.at(0, 0), 600);

  pose.at(1, pats_x_column(pats_joint::kRShoulder)) = -100;  // one frame shows the right one: PATS' rule
  EXPECT_EQ(pats_shoulder_scale_source(pose), ShoulderScaleSource::kRight);
  EXPECT_NEAR(normalize_pats_pose(pose).at(1, pats_x_column(3)), 5 * 167.0 / 100.0, 1e-9);

  Array2D<double> neither(2, 104, 0.0);
  neither.at(0, pats_x_column(3)) = 5;
  EXPECT_EQ(pats_shoulder_scale_source(neither), ShoulderScaleSource::kNone);
  EXPECT_EQ(pats_shoulder_scales(neither), (std::vector<double>{1.0, 1.0}));
}

TEST(PoseNormalization, RelativeAbsoluteRoundTrip) {
  Array2D<double> abs(1, 104, 0.0);
  for (int j = 0; j < 52; ++j) { abs.at(0, pats_x_column(j)) = 100 + j; abs.at(0, pats_y_column(j)) = 200 - j; }
  const auto rel = absolute_to_pats_relative(abs);
  EXPECT_DOUBLE_EQ(rel.at(0, pats_x_column(0)), 100);
  EXPECT_DOUBLE_EQ(rel.at(0, pats_x_column(5)), 5);
  EXPECT_DOUBLE_EQ(rel.at(0, pats_y_column(5)), -5);
  const auto back = pats_relative_to_absolute(rel);
  for (std::size_t c = 0; c < 104; ++c) EXPECT_DOUBLE_EQ(back.at(0, c), abs.at(0, c));
}

TEST(PatsSkeleton, DefaultJointsAreElevenNonFingerJointsWithoutNeck) {
  const auto joints = default_model_joints();
  ASSERT_EQ(joints.size(), 11u);
  for (int j : joints) {
    EXPECT_NE(j, 0);
    EXPECT_TRUE(j <= 10 || j == 31);
  }
  EXPECT_EQ(pats_joint_name(3), "RWrist");
  EXPECT_EQ(pats_joint_name(31), "RHandRoot");
  EXPECT_EQ(pats_joint_name(12), "LThumb2");
  EXPECT_EQ(kPatsParents[31], 3);
}

}  // namespace
}  // namespace zsm
