#include "eval/baseline_systems.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "eval/content_features.h"

namespace zsm {
namespace {

// One joint (2 columns); frame t of a segment at (value, -value).
Array2D<double> constant_pose(std::size_t T, double value) {
  Array2D<double> p(T, 2);
  for (std::size_t t = 0; t < T; ++t) p.at(t, 0) = value, p.at(t, 1) = -value;
  return p;
}

EvaluationInputs two_speaker_inputs() {
  EvaluationInputs in;
  in.joints = {3};
  in.window_frames = 4;
  // 2 windows of the source: 4 + 2 frames.
  in.cases.push_back(EvaluationCase{.source_interval = "s1",
                                    .source_speaker = "a",
                                    .target_speaker = "b",
                                    .condition = TargetCondition::seen,
                                    .source_pose = constant_pose(6, 1.0),
                                    .source_content = {{1, 0}, {0, 1}},
                                    .ground_truth = std::nullopt});
  in.speaker_segments["b"] = {{"b1", constant_pose(4, 10.0), {0.9, 0.1}}, {"b2", constant_pose(2, 20.0), {0.1, 0.9}}};
  return in;
}

TEST(BaselineSystems, SourceGivesTheSourcesOwnPoses) {
  const auto in = two_speaker_inputs();
  const auto out = source_gestures_baseline().generate(in);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].values, in.cases[0].source_pose.values);
}

TEST(BaselineSystems, MeanPoseIsTheTargetsMeanOverAllFramesHeldStill) {
  const auto in = two_speaker_inputs();
  const auto out = target_mean_pose_baseline().generate(in);
  ASSERT_EQ(out[0].rows, 6u);
  // (4 x 10 + 2 x 20) / 6 frames = 13.333...
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_NEAR(out[0].at(t, 0), 80.0 / 6, 1e-12);
    EXPECT_NEAR(out[0].at(t, 1), -80.0 / 6, 1e-12);
  }
}

TEST(BaselineSystems, NearestNeighbourTakesTheClosestSegmentPerWindow) {
  const auto in = two_speaker_inputs();
  const auto out = nearest_neighbour_baseline().generate(in);
  ASSERT_EQ(out[0].rows, 6u);
  for (std::size_t t = 0; t < 4; ++t) EXPECT_EQ(out[0].at(t, 0), 10.0);  // window 0 ~ b1
  for (std::size_t t = 4; t < 6; ++t) EXPECT_EQ(out[0].at(t, 0), 20.0);  // window 1 ~ b2
}

TEST(BaselineSystems, CounterfactualGivesTheGroundTruthAndNeedsIt) {
  auto in = two_speaker_inputs();
  try {
    counterfactual_reference().generate(in);
    FAIL() << "no error for a pair without ground truth";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(s1, b) has no counterfactual"), std::string::npos) << e.what();
  }
  in.cases[0].ground_truth = constant_pose(6, 7.0);
  const auto out = counterfactual_reference().generate(in);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].values, in.cases[0].ground_truth->values);
}

TEST(BaselineSystems, ATargetWithoutSegmentsIsAnError) {
  auto in = two_speaker_inputs();
  in.speaker_segments.clear();
  EXPECT_THROW(target_mean_pose_baseline().generate(in), Error);
  EXPECT_THROW(nearest_neighbour_baseline().generate(in), Error);
}

TEST(BaselineSystems, RunPoseSystemsChecksShapesAndNamesTheSystem) {
  const auto in = two_speaker_inputs();
  PoseSystem bad{"short", SystemRole::model, [](const EvaluationInputs&) { return SystemPoses{Array2D<double>(5, 2)}; }};
  try {
    run_pose_systems(in, {bad});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("short"), std::string::npos) << e.what();
  }
  const auto ok = run_pose_systems(in, default_baselines());
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].size(), 3u);
  EXPECT_TRUE(ok[0].count("nearest_neighbour"));
}

TEST(ContentFeatures, BlocksAreCentredUnitVectorsOfTheMeans) {
  Array2D<float> text(2, 2), mel(2, 4);  // mel: 2 windows of 2 bins per frame
  text.values = {1, 3, 3, 5};            // mean (2, 4) -> centred (-1, 1) -> unit (-0.707, 0.707)
  mel.values = {0, 2, 0, 2, 0, 2, 0, 2};  // bin means (0, 2) -> (-1, 1) -> unit
  const auto f = content_features(text, mel, 2, 0, 2);
  ASSERT_EQ(f.size(), 4u);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(f[0], -h, 1e-12);
  EXPECT_NEAR(f[1], h, 1e-12);
  EXPECT_NEAR(f[2], -h, 1e-12);
  EXPECT_NEAR(f[3], h, 1e-12);
  const auto windows = content_feature_windows(text, mel, 2, 1);
  EXPECT_EQ(windows.size(), 2u);
  EXPECT_THROW(content_features(text, Array2D<float>(3, 4), 2, 0, 2), Error);
  EXPECT_THROW(content_features(text, mel, 3, 0, 2), Error);
}

}  // namespace
}  // namespace zsm
