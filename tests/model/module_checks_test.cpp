#include "model/module_checks.h"

#include <gtest/gtest.h>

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
  EXPECT_EQ(shapes.at("h_style"), (Shape{3, 128 + 64 + 128}));
  EXPECT_EQ(shapes.at("poses"), (Shape{3, 64, 22}));
  EXPECT_EQ(shapes.at("discriminator"), (Shape{3, 128 + 64 + 128}));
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
