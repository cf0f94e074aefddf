#include "eval/pose_accuracy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "eval/pose_layout.h"

namespace zsm {
namespace {

// (T, 2J) with joint k at (x[k] + t, y[k]) in frame t.
Array2D<double> poses(std::size_t T, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t J = x.size();
  Array2D<double> p(T, 2 * J);
  for (std::size_t t = 0; t < T; ++t)
    for (std::size_t k = 0; k < J; ++k) {
      p.at(t, k) = x[k] + static_cast<double>(t);
      p.at(t, J + k) = y[k];
    }
  return p;
}

TEST(PoseAccuracy, L1IsTheMeanAbsoluteDifferenceOverFramesJointsAndCoordinates) {
  const auto truth = poses(4, {0, 10, 20}, {0, 5, 40});
  auto predicted = truth;
  // Joint 1: x off by 3, y off by 1 in every frame; joint 2 off by 100 but not evaluated.
  for (std::size_t t = 0; t < 4; ++t) {
    predicted.at(t, 1) += 3;
    predicted.at(t, 3 + 1) -= 1;
    predicted.at(t, 2) += 100;
  }
  // Joints 0 and 1 evaluated: per frame |0|+|0|+|3|+|1| over 4 values = 1.
  EXPECT_DOUBLE_EQ(pose_l1(predicted, truth, {0, 1}), 1.0);
  EXPECT_DOUBLE_EQ(pose_l1(predicted, truth, {1}), 2.0);
  EXPECT_DOUBLE_EQ(pose_l1(truth, truth, {0, 1, 2}), 0.0);
}

TEST(PoseAccuracy, PckThresholdIsAlphaTimesTheLargerSideOfTheTruthsBox) {
  // Box of the truth: x 0..100 (width 100), y 0..40 (height 40): threshold 0.1 * 100 = 10 px.
  const auto truth = poses(1, {0, 50, 100}, {0, 40, 20});
  auto predicted = truth;
  predicted.at(0, 0) += 6, predicted.at(0, 3 + 0) += 8;  // joint 0: 10 px off: not strictly below 10
  predicted.at(0, 1) += 9.9;                              // joint 1: 9.9 px: correct at 0.1
  predicted.at(0, 2) += 15;                               // joint 2: 15 px: only at 0.2 (20 px)
  EXPECT_DOUBLE_EQ(pose_pck(predicted, truth, {0, 1, 2}, 0.1), 1.0 / 3);
  EXPECT_DOUBLE_EQ(pose_pck(predicted, truth, {0, 1, 2}, 0.2), 1.0);
  const PoseAccuracy a = pose_accuracy(predicted, truth, {0, 1, 2});
  EXPECT_DOUBLE_EQ(a.pck_01, 1.0 / 3);
  EXPECT_DOUBLE_EQ(a.pck_02, 1.0);
  EXPECT_DOUBLE_EQ(a.pck, (1.0 / 3 + 1.0) / 2);
}

TEST(PoseAccuracy, PckBoxIsTakenOverAllJointsEvenUnevaluatedOnes) {
  // Joint 2 (not evaluated) stretches the box to width 200: threshold 20 at alpha 0.1.
  const auto truth = poses(2, {0, 10, 200}, {0, 0, 0});
  auto predicted = truth;
  for (std::size_t t = 0; t < 2; ++t) predicted.at(t, 1) += 15;
  EXPECT_DOUBLE_EQ(pose_pck(predicted, truth, {0, 1}, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(pose_pck(predicted, truth, {0, 1}, 0.05), 0.5);  // 10 px: joint 0 only
}

TEST(PoseAccuracy, ShapeMismatchIsAnErrorAndEmptyInputIsNaN) {
  const auto a = poses(3, {0, 1}, {0, 1});
  const auto b = poses(4, {0, 1}, {0, 1});
  EXPECT_THROW(pose_l1(a, b, {0}), Error);
  EXPECT_THROW(pose_pck(a, a, {2}, 0.1), Error);
  EXPECT_TRUE(std::isnan(pose_l1(a, a, {})));
  EXPECT_TRUE(std::isnan(pose_pck(Array2D<double>(0, 4), Array2D<double>(0, 4), {0}, 0.1)));
}

TEST(PoseLayout, PositionsExceptMaskedJointsAndTheirColumns) {
  const std::vector<int> joints = {1, 2, 7, 3, 8};
  const auto kept = joint_positions_except(joints, {0, 7, 8, 9});
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(xy_columns(kept, joints.size()), (std::vector<std::size_t>{0, 1, 3, 5, 6, 8}));
}

TEST(PoseLayout, SubsetToPatsColumns) {
  Array2D<double> p(1, 4);
  p.values = {1, 2, 3, 4};  // joint 3 at (1, 3), joint 6 at (2, 4)
  const auto full = pats_pose_from_subset(p, {3, 6});
  ASSERT_EQ(full.cols, 104u);
  EXPECT_EQ(full.at(0, 3), 1);
  EXPECT_EQ(full.at(0, 6), 2);
  EXPECT_EQ(full.at(0, 52 + 3), 3);
  EXPECT_EQ(full.at(0, 52 + 6), 4);
  EXPECT_EQ(full.at(0, 0), 0);
  EXPECT_THROW(pats_pose_from_subset(p, {3}), Error);
}

}  // namespace
}  // namespace zsm
