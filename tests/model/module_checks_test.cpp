#include "model/module_checks.h"

#include <gtest/gtest.h>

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

TEST(ZsmstmModules, GeneratorIsCausal) {
  const ModelConfig c = ModelConfig::cpu();
  for (int k : {0, 20, 62}) {
    const CausalityProbe p = probe_generator_causality(c, k);
    EXPECT_EQ(p.max_change_before, 0.0) << "frame " << k + 1 << " leaked into frames <= " << k;
    EXPECT_GT(p.max_change_after, 1e-4) << "the perturbation at frame " << k + 1 << " had no effect at all";
  }
}

TEST(StyleModalities, ParseAndPrint) {
  EXPECT_EQ(style_modalities_to_string(parse_style_modalities("pose,text")), "text,pose");
  EXPECT_EQ(parse_style_modalities("text,speech,pose"), StyleModalities{});
  EXPECT_THROW(parse_style_modalities("gaze"), Error);
  EXPECT_THROW(parse_style_modalities(""), Error);
}

}  // namespace
}  // namespace zsm
