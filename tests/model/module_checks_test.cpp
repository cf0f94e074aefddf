#include "model/module_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "model/style_modalities.h"
#include "tests/model/toy_gesture_corpus.h"

namespace zsm {
namespace {

using Shape = std::vector<std::int64_t>;

TEST(ZsmstmModules, OutputShapesFollowTheConfig) {
  const ModelConfig c = ModelConfig::cpu();
  const auto shapes = module_output_shapes(c, StyleModalities{}, 3);
  EXPECT_EQ(shapes.at("speech_frames"), (Shape{3, 64, 128}));
  EXPECT_EQ(shapes.at("speech_cls"), (Shape{3, 128}));
  EXPECT_EQ(shapes.at("h_content"), (Shape{3, 64, 128 + 64}));
  EXPECT_EQ(shapes.at("h_style"), (Shape{3, 128 + 64 + 128 + 3 * 22}));  // + the pose statistics
  EXPECT_EQ(shapes.at("poses"), (Shape{3, 64, 22}));
  EXPECT_EQ(shapes.at("discriminator"), (Shape{3, 128 + 64 + 128 + 3 * 22}));
}

TEST(ZsmstmModules, SeveralPatchesPerFrameAndAblationsKeepShapes) {
  ModelConfig c = testing::toy_config();
  c.speech_freq_patch = 4;  // 2 patches per pose frame
  for (const char* m : {"text,speech,pose", "speech,pose", "text,pose", "text,speech", "pose"}) {
    const auto shapes = module_output_shapes(c, parse_style_modalities(m), 2);
    EXPECT_EQ(shapes.at("speech_frames"), (Shape{2, c.segment_frames, 32})) << m;
    EXPECT_EQ(shapes.at("h_style"), (Shape{2, c.style_dim()})) << m;
    EXPECT_EQ(shapes.at("poses"), (Shape{2, c.segment_frames, 6})) << m;
  }
}

// style_pose_statistics appends, per pose column, the segment's mean, standard deviation and mean
// absolute frame difference to h_style; computed here by hand on a pose with known columns.
TEST(ZsmstmModules, StylePoseStatisticsAreTheReferencePosesMeanSpreadAndSpeed) {
  ModelConfig c = testing::toy_config();
  c.style_pose_statistics = false;
  EXPECT_TRUE(style_statistics_of(c, StyleModalities{}, std::vector<float>(c.segment_frames * c.pose_dim(), 0.f)).empty());
  c.style_pose_statistics = true;
  const int frames = c.segment_frames, columns = c.pose_dim();
  EXPECT_EQ(c.style_dim(), c.content_dim() + c.style_lstm_hidden + 3 * columns);
  std::vector<float> pose(static_cast<std::size_t>(frames * columns));
  for (int t = 0; t < frames; ++t)
    for (int k = 0; k < columns; ++k) pose[t * columns + k] = static_cast<float>(0.5 * k - 1 + (k + 1) * 0.1 * std::sin(0.3 * t * (k + 1)));
  const auto got = style_statistics_of(c, StyleModalities{}, pose);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(3 * columns));
  for (int k = 0; k < columns; ++k) {
    double sum = 0, squares = 0, speed = 0;
    for (int t = 0; t < frames; ++t) sum += pose[t * columns + k];
    const double mean = sum / frames;
    for (int t = 0; t < frames; ++t) squares += (pose[t * columns + k] - mean) * (pose[t * columns + k] - mean);
    for (int t = 1; t < frames; ++t) speed += std::abs(pose[t * columns + k] - pose[(t - 1) * columns + k]);
    EXPECT_NEAR(got[k], mean, 1e-5) << "column " << k;
    EXPECT_NEAR(got[columns + k], std::sqrt(squares / frames), 1e-5) << "column " << k;
    EXPECT_NEAR(got[2 * columns + k], speed / (frames - 1), 1e-5) << "column " << k;
  }
  // The ablation without pose sees none of it.
  for (float v : style_statistics_of(c, parse_style_modalities("text,speech"), pose)) EXPECT_EQ(v, 0.f);
}

// With style_pose_statistics the generator predicts the deviation from the style's mean pose: with
// its last layer silent it outputs exactly that mean, read from h_style; without, nothing.
TEST(ZsmstmModules, GeneratorAddsTheStylesMeanPoseWithStylePoseStatistics) {
  ModelConfig c = testing::toy_config();
  c.style_pose_statistics = true;
  std::vector<float> h_style(static_cast<std::size_t>(c.style_dim()));
  for (std::size_t i = 0; i < h_style.size(); ++i) h_style[i] = 0.01f * static_cast<float>(i) - 0.7f;
  const auto got = generator_output_without_its_out_layer(c, h_style);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(c.pose_dim()));
  const std::size_t mean_at = static_cast<std::size_t>(c.content_dim() + c.style_lstm_hidden);
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], h_style[mean_at + k]) << "column " << k;
  c.style_pose_statistics = false;
  h_style.resize(static_cast<std::size_t>(c.style_dim()));
  for (float v : generator_output_without_its_out_layer(c, h_style)) EXPECT_EQ(v, 0.f);
}

// The decoder's mask is causal: without smoothing, output t moves with inputs 0..t only.
TEST(ZsmstmModules, GeneratorDecoderIsCausal) {
  ModelConfig c = ModelConfig::cpu();
  c.output_smoothing = 0;
  for (int k : {1, 21, 63}) {
    const auto change = generator_change_per_frame(c, k);
    ASSERT_EQ(change.size(), static_cast<std::size_t>(c.segment_frames));
    for (int t = 0; t < k; ++t) EXPECT_EQ(change[t], 0.0) << "input frame " << k << " leaked into output frame " << t;
    EXPECT_GT(change[k], 1e-4) << "the perturbation at frame " << k << " had no effect there";
  }
}

// output_smoothing: each pass is the [1 2 1] / 4 filter over frames with the edges repeated,
// applied to what the same generator outputs without it; it reaches one frame back per pass.
TEST(ZsmstmModules, OutputSmoothingIsTheBinomialFilterOverFrames) {
  ModelConfig c = testing::toy_config();
  c.style_pose_statistics = false;
  c.output_smoothing = 0;
  const auto plain = generator_poses(c);
  std::vector<double> want(plain.begin(), plain.end());
  const std::size_t frames = static_cast<std::size_t>(c.segment_frames), columns = static_cast<std::size_t>(c.pose_dim());
  ASSERT_EQ(want.size(), frames * columns);
  for (int passes = 1; passes <= 2; ++passes) {
    const std::vector<double> before = want;
    for (std::size_t t = 0; t < frames; ++t)
      for (std::size_t k = 0; k < columns; ++k) {
        const double prev = before[(t == 0 ? 0 : t - 1) * columns + k], next = before[(t + 1 == frames ? t : t + 1) * columns + k];
        want[t * columns + k] = 0.25 * prev + 0.5 * before[t * columns + k] + 0.25 * next;
      }
    c.output_smoothing = passes;
    const auto got = generator_poses(c);
    double largest = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(got[i], want[i], 1e-5) << passes << " passes, frame " << i / columns << ", column " << i % columns;
      largest = std::max(largest, std::abs(want[i] - before[i]));
    }
    EXPECT_GT(largest, 1e-3) << "the filter changed nothing: the check could not fail";
  }
  const int k = 20;
  const auto change = generator_change_per_frame(c, k);
  ASSERT_EQ(change.size(), frames);
  for (int t = 0; t < k - c.output_smoothing; ++t) EXPECT_EQ(change[t], 0.0) << "output frame " << t;
  EXPECT_GT(change[k - c.output_smoothing], 1e-6) << "the smoothing did not reach back " << c.output_smoothing << " frames";
}

TEST(StyleModalities, ParseAndPrint) {
  EXPECT_EQ(style_modalities_to_string(parse_style_modalities("pose,text")), "text,pose");
  EXPECT_EQ(parse_style_modalities("text,speech,pose"), StyleModalities{});
  EXPECT_THROW(parse_style_modalities("gaze"), Error);
  EXPECT_THROW(parse_style_modalities(""), Error);
}

}  // namespace
}  // namespace zsm
