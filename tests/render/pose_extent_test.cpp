// Where a pose track's joints lie against a picture (render/pose_extent.h).
#include "render/pose_extent.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pose/pats_skeleton.h"

namespace zsm {
namespace {

TEST(PoseExtent, CountsFiniteJointPositionsOutsideThePicture) {
  // Two frames; every joint missing (NaN) but three: (10, 10) inside, (160, 50) just outside a
  // 160x120 picture (x = width), (-1, 130) outside on both axes.
  Array2D<double> absolute(2, 2 * kPatsSkeletonJoints, std::nan(""));
  const auto put = [&](std::size_t t, int joint, double x, double y) {
    absolute.at(t, static_cast<std::size_t>(pats_x_column(joint))) = x;
    absolute.at(t, static_cast<std::size_t>(pats_y_column(joint))) = y;
  };
  put(0, 0, 10, 10);
  put(0, 3, 160, 50);
  put(1, 0, -1, 130);
  absolute.at(1, static_cast<std::size_t>(pats_x_column(4))) = 20;  // x without y: not a position
  put(0, 5, 2000, 2000);  // not counted: joint 5 is not asked for
  const int joints[] = {0, 3, 4};
  const PoseExtent e = pose_extent(absolute, {160, 120}, joints);
  EXPECT_EQ(e.points, 3u);
  EXPECT_EQ(e.outside, 2u);
  EXPECT_DOUBLE_EQ(e.outside_share(), 2.0 / 3);
  EXPECT_DOUBLE_EQ(e.min_x, -1);
  EXPECT_DOUBLE_EQ(e.max_x, 160);
  EXPECT_DOUBLE_EQ(e.min_y, 10);
  EXPECT_DOUBLE_EQ(e.max_y, 130);
  EXPECT_EQ(pose_extent(Array2D<double>(1, 2 * kPatsSkeletonJoints, std::nan("")), {160, 120}, joints).outside_share(), 0.0);
}

}  // namespace
}  // namespace zsm
