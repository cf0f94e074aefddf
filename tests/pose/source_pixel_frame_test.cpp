// pose/normalize-unit poses placed in a source interval's pixel frame, and generated poses
// completed to 52 joints (pose/pose_normalization.h, pose/generated_pose_completion.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "pose/generated_pose_completion.h"
#include "pose/pats_skeleton.h"
#include "pose/pose_normalization.h"

namespace zsm {
namespace {

// A pose/data whose shoulder length changes per frame (the speaker moves toward the camera).
Array2D<double> source_pose_data(std::size_t frames) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-80, 80);
  Array2D<double> p(frames, 104);
  for (std::size_t t = 0; t < frames; ++t) {
    for (int j = 1; j < 52; ++j) {
      p.at(t, static_cast<std::size_t>(pats_x_column(j))) = u(rng);
      p.at(t, static_cast<std::size_t>(pats_y_column(j))) = u(rng);
    }
    p.at(t, static_cast<std::size_t>(pats_x_column(0))) = 600 + static_cast<double>(t);
    p.at(t, static_cast<std::size_t>(pats_y_column(0))) = 300;
    p.at(t, static_cast<std::size_t>(pats_x_column(1))) = -50.0 - static_cast<double>(t);  // shoulder length 50 + t
    p.at(t, static_cast<std::size_t>(pats_y_column(1))) = 0;
  }
  return p;
}

TEST(SourcePixelFrame, InvertsNormalizeForTheSourceItself) {
  const auto data = source_pose_data(6);
  const auto back = pats_normalized_to_source_pixels(normalize_pats_pose(data), data);
  for (std::size_t i = 0; i < data.values.size(); ++i) EXPECT_NEAR(back.values[i], data.values[i], 1e-9);
}

TEST(SourcePixelFrame, PlacesAnotherPoseAtTheSourcesNeckAndScale) {
  const auto data = source_pose_data(4);
  Array2D<double> generated(3, 104);
  generated.at(2, static_cast<std::size_t>(pats_x_column(3))) = 167;  // one shoulder width to the side
  generated.at(2, static_cast<std::size_t>(pats_x_column(0))) = -5;   // ignored: the neck is the source's
  const auto out = pats_normalized_to_source_pixels(generated, data);
  ASSERT_EQ(out.rows, 3u);
  EXPECT_DOUBLE_EQ(out.at(2, static_cast<std::size_t>(pats_x_column(0))), 602);
  EXPECT_DOUBLE_EQ(out.at(2, static_cast<std::size_t>(pats_y_column(0))), 300);
  EXPECT_NEAR(out.at(2, static_cast<std::size_t>(pats_x_column(3))), 52, 1e-9);  // frame 2's shoulder is 52 px
  // normalize_pats_pose of the result (with the source's shoulders) is the generated pose again.
  EXPECT_THROW(pats_normalized_to_source_pixels(Array2D<double>(5, 104), data), Error);
  EXPECT_THROW(pats_normalized_to_source_pixels(Array2D<double>(2, 10), data), Error);
}

TEST(GeneratedPoseCompletion, GeneratedJointsNeckFromSourceOthersAtRestOnTheirAnchors) {
  const std::vector<int> joints = {3, 6, 2};  // RWrist, LWrist, RElbow
  Array2D<float> g(2, 6);
  g.at(1, 0) = 10;   // RWrist x
  g.at(1, 3) = -20;  // RWrist y
  std::vector<double> rest(104, 0.0);
  const auto rx = [](int j) { return static_cast<std::size_t>(pats_x_column(j)); };
  const auto ry = [](int j) { return static_cast<std::size_t>(pats_y_column(j)); };
  rest[rx(3)] = 100;
  rest[rx(31)] = 104;  // RHandRoot 4 px right of the rest wrist
  rest[rx(32)] = 107;  // a right thumb joint, 3 px further
  rest[rx(5)] = 55;    // LElbow: no generated ancestor (LShoulder, neck)
  Array2D<double> neck(2, 104);
  neck.at(1, rx(0)) = 640;
  neck.at(1, ry(0)) = 360;
  const auto out = complete_generated_pose(g, joints, rest, neck);
  ASSERT_EQ(out.cols, 104u);
  EXPECT_EQ(out.at(1, rx(3)), 10);
  EXPECT_EQ(out.at(1, ry(3)), -20);
  EXPECT_EQ(out.at(1, rx(0)), 640);
  EXPECT_EQ(out.at(1, ry(0)), 360);
  EXPECT_EQ(out.at(1, rx(31)), 14);  // follows the generated wrist
  EXPECT_EQ(out.at(1, rx(32)), 17);
  EXPECT_EQ(out.at(1, ry(32)), -20);
  EXPECT_EQ(out.at(1, rx(5)), 55);   // stays at rest
  EXPECT_THROW(complete_generated_pose(g, {3, 6}, rest, neck), Error);
  EXPECT_THROW(complete_generated_pose(g, {0, 6, 2}, rest, neck), Error);
}

TEST(GeneratedPoseCompletion, MeanPoseFrame) {
  Array2D<double> p(2, 2);
  p.values = {1, 2, 3, 6};
  EXPECT_EQ(mean_pose_frame(p), (std::vector<double>{2, 4}));
}

}  // namespace
}  // namespace zsm
