#include "render/skeleton_drawing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/pats_interval.h"

namespace zsm {
namespace {

// A skeleton with every joint at the neck except the right arm, which runs right from (100, 100).
struct Arm {
  std::array<double, kPatsSkeletonJoints> x{}, y{};
  Arm() {
    x.fill(100);
    y.fill(100);
    x[pats_joint::kRShoulder] = 140;
    x[pats_joint::kRElbow] = 180;
    x[pats_joint::kRWrist] = 220;
    for (int j = pats_joint::kRHandRoot; j < kPatsSkeletonJoints; ++j) x[static_cast<std::size_t>(j)] = 220;
  }
};

bool painted(const cv::Mat& img, int x, int y) { return img.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0); }

SkeletonDrawStyle plain() {
  SkeletonDrawStyle s;
  s.antialiased = false;
  s.joint_radius = 0;
  return s;
}

TEST(SkeletonDrawing, DrawsEachBoneInItsColour) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  SkeletonDrawStyle style = plain();
  style.bone_colour[pats_joint::kRElbow] = cv::Scalar(0, 0, 255);
  draw_pats_skeleton(img, Arm().x, Arm().y, style);
  // The bone shoulder -> elbow is the elbow's colour.
  EXPECT_EQ(img.at<cv::Vec3b>(100, 160), cv::Vec3b(0, 0, 255));
  EXPECT_TRUE(painted(img, 120, 100));   // neck -> shoulder
  EXPECT_TRUE(painted(img, 200, 100));   // elbow -> wrist
  EXPECT_FALSE(painted(img, 150, 150));  // nothing there
  EXPECT_FALSE(painted(img, 250, 100));  // beyond the wrist
}

TEST(SkeletonDrawing, JointSubsetDropsBonesWithAMissingEnd) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  SkeletonDrawStyle style = plain();
  style.joints = {pats_joint::kNeck, pats_joint::kRShoulder, pats_joint::kRWrist};  // no elbow
  draw_pats_skeleton(img, Arm().x, Arm().y, style);
  EXPECT_TRUE(painted(img, 120, 100));
  EXPECT_FALSE(painted(img, 160, 100));
  EXPECT_FALSE(painted(img, 200, 100));
}

TEST(SkeletonDrawing, ScaleAndOffsetMoveTheDrawing) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  SkeletonDrawStyle style = plain();
  style.scale = 0.5;
  style.offset = {10, 20};
  draw_pats_skeleton(img, Arm().x, Arm().y, style);
  // Elbow -> wrist now runs from (100, 70) to (120, 70).
  EXPECT_TRUE(painted(img, 110, 70));
  EXPECT_FALSE(painted(img, 200, 100));
}

TEST(SkeletonDrawing, LineWidthsAreSettings) {
  cv::Mat thin(200, 300, CV_8UC3, cv::Scalar(0, 0, 0)), thick = thin.clone();
  SkeletonDrawStyle style = plain();
  style.body_line_width = 1;
  draw_pats_skeleton(thin, Arm().x, Arm().y, style);
  style.body_line_width = 9;
  draw_pats_skeleton(thick, Arm().x, Arm().y, style);
  EXPECT_FALSE(painted(thin, 160, 104));
  EXPECT_TRUE(painted(thick, 160, 104));
}

TEST(SkeletonDrawing, NonFiniteJointsAreSkipped) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  Arm arm;
  arm.x[pats_joint::kRElbow] = std::numeric_limits<double>::quiet_NaN();
  draw_pats_skeleton(img, arm.x, arm.y, plain());
  EXPECT_TRUE(painted(img, 120, 100));
  EXPECT_FALSE(painted(img, 160, 100));
  EXPECT_FALSE(painted(img, 200, 100));
}

TEST(SkeletonDrawing, PatsRelativeFrameIsDrawnAtTheNeck) {
  Array2D<double> pose(1, kPatsPoseColumns, 0.0);
  pose.at(0, pats_x_column(0)) = 100;  // absolute neck
  pose.at(0, pats_y_column(0)) = 100;
  pose.at(0, pats_x_column(pats_joint::kRShoulder)) = 50;  // relative
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  SkeletonDrawStyle style = plain();
  style.joints = {pats_joint::kNeck, pats_joint::kRShoulder};
  draw_pats_pose_frame(img, pose, 0, style, true);
  EXPECT_TRUE(painted(img, 140, 100));
  EXPECT_FALSE(painted(img, 30, 100));
}

}  // namespace
}  // namespace zsm
