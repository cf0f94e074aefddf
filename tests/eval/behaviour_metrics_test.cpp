#include "eval/behaviour_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pose/pats_skeleton.h"
#include "core/pats_interval.h"

namespace zsm {
namespace {

// A (T, 104) pose where joint j moves as f(t) along x and g(t) along y; other joints stay at 0.
template <typename F, typename G>
Array2D<double> moving_joint(std::size_t T, int joint, F fx, G fy) {
  Array2D<double> pose(T, kPatsPoseColumns, 0.0);
  for (std::size_t t = 0; t < T; ++t) {
    pose.at(t, static_cast<std::size_t>(pats_x_column(joint))) = fx(static_cast<double>(t));
    pose.at(t, static_cast<std::size_t>(pats_y_column(joint))) = fy(static_cast<double>(t));
  }
  return pose;
}

TEST(BehaviourMetrics, ConstantVelocityHasNoAccelerationOrJerk) {
  // 3 px right and 4 px down per frame: 5 px/frame = 75 px/s at 15 fps.
  const auto pose = moving_joint(30, 3, [](double t) { return 3 * t; }, [](double t) { return 4 * t; });
  const BehaviourMetrics m = compute_behaviour_metrics(pose, {3}, {3});
  EXPECT_NEAR(m.velocity, 75.0, 1e-9);
  EXPECT_NEAR(m.acceleration, 0.0, 1e-9);
  EXPECT_NEAR(m.jerk, 0.0, 1e-9);
  EXPECT_NEAR(m.wrist_velocity, 75.0, 1e-9);
}

TEST(BehaviourMetrics, QuadraticMotionHasConstantAcceleration) {
  // x = t^2 (frames): second difference 2 px/frame^2 = 450 px/s^2; third difference 0.
  const auto pose = moving_joint(20, 6, [](double t) { return t * t; }, [](double) { return 0.0; });
  EXPECT_NEAR(mean_derivative_magnitude(pose, {6}, 2, 15.0), 2 * 225.0, 1e-6);
  EXPECT_NEAR(mean_derivative_magnitude(pose, {6}, 3, 15.0), 0.0, 1e-6);
  // Cubic: third difference 6 px/frame^3.
  const auto cubic = moving_joint(20, 6, [](double t) { return t * t * t; }, [](double) { return 0.0; });
  EXPECT_NEAR(mean_derivative_magnitude(cubic, {6}, 3, 1.0), 6.0, 1e-6);
}

TEST(BehaviourMetrics, AveragesOverJointsIncludingStillOnes) {
  const auto pose = moving_joint(10, 3, [](double t) { return 2 * t; }, [](double) { return 0.0; });
  // Joint 6 stays still: the mean over {3, 6} is half joint 3's speed.
  EXPECT_NEAR(mean_derivative_magnitude(pose, {3, 6}, 1, 1.0), 1.0, 1e-12);
}

TEST(BehaviourMetrics, BoundingBoxPerimeterOfKnownPoints) {
  Array2D<double> pose(2, kPatsPoseColumns, 0.0);
  // Frame 0: joints 1 and 2 at (0, 0) and (10, 5): perimeter 30. Frame 1: (-5, 0), (5, 20): 60.
  pose.at(0, pats_x_column(2)) = 10;
  pose.at(0, pats_y_column(2)) = 5;
  pose.at(1, pats_x_column(1)) = -5;
  pose.at(1, pats_x_column(2)) = 5;
  pose.at(1, pats_y_column(2)) = 20;
  EXPECT_NEAR(mean_bounding_box_perimeter(pose, {1, 2}), 45.0, 1e-12);
}

TEST(BehaviourMetrics, ShortSequencesGiveZeroNotGarbage) {
  Array2D<double> pose(2, kPatsPoseColumns, 1.0);
  EXPECT_EQ(mean_derivative_magnitude(pose, {3}, 3, 15.0), 0.0);
  EXPECT_EQ(mean_derivative_magnitude(pose, {}, 1, 15.0), 0.0);
}

TEST(BehaviourMetrics, DistanceIsAbsoluteDifferencePerMetric) {
  BehaviourMetrics a, b;
  a.velocity = 3;
  b.velocity = 5;
  a.bbox_perimeter = 10;
  b.bbox_perimeter = 4;
  const BehaviourMetrics d = metric_distance(a, b);
  EXPECT_EQ(d.velocity, 2);
  EXPECT_EQ(d.bbox_perimeter, 6);
  EXPECT_EQ(behaviour_metric_values(d).size(), behaviour_metric_names().size());
}

}  // namespace
}  // namespace zsm
