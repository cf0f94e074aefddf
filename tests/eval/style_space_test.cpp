#include "eval/style_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(StyleSpace, SpearmanOfKnownLists) {
  EXPECT_DOUBLE_EQ(spearman_correlation({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman_correlation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_DOUBLE_EQ(spearman_correlation({1, 2, 3, 4, 5}, {1, 4, 9, 16, 25}), 1.0);  // monotone, not linear
  // Ties get their mean rank: ranks (0.5, 0.5, 2) against (0, 1, 2): r = 0.866...
  EXPECT_NEAR(spearman_correlation({1, 1, 2}, {1, 2, 3}), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_TRUE(std::isnan(spearman_correlation({1, 2}, {1, 2})));
  EXPECT_TRUE(std::isnan(spearman_correlation({1, 1, 1}, {1, 2, 3})));
}

// Three speakers along three axes; the unseen one's segments lie nearer another speaker's mean.
TEST(StyleSpace, CountsNearestMeansPerConditionAndCorrelatesWithParameters) {
  const std::vector<std::string> speakers{"a", "b", "u"};
  const std::vector<std::vector<float>> means{{1, 0, 0}, {0, 1, 0}, {0.1f, 0.2f, 1}};
  Array2D<float> vectors(6, 3);
  const float rows[6][3] = {{1, 0.1f, 0}, {0.9f, 0, 0.1f}, {0, 1, 0}, {0.2f, 0.8f, 0}, {0, 1, 0.3f}, {0, 0.1f, 1}};
  for (std::size_t r = 0; r < 6; ++r)
    for (std::size_t c = 0; c < 3; ++c) vectors.at(r, c) = rows[r][c];
  const std::vector<std::uint32_t> speaker_of_row{0, 0, 1, 1, 2, 2};
  const std::map<std::string, std::string> condition{{"a", "seen"}, {"b", "seen"}, {"u", "unseen"}};
  // Mean-style distances: a-b 1, a-u 0.90, b-u 0.80; parameter distances in that order: rho = 1.
  const std::map<std::string, std::vector<double>> params{{"a", {0}}, {"b", {10}}, {"u", {7}}};
  const auto r = check_style_space(vectors, speaker_of_row, speakers, means, condition, params);
  EXPECT_EQ(r.segments.at("seen"), 4u);
  EXPECT_EQ(r.own.at("seen"), 4u);
  EXPECT_EQ(r.segments.at("unseen"), 2u);
  EXPECT_EQ(r.own.at("unseen"), 1u);  // (0, 1, 0.3) is nearer b's mean
  EXPECT_EQ(r.speaker_pairs, 3u);
  EXPECT_NEAR(r.spearman, 1.0, 1e-12);
  // Parameter distances a-b 1, a-u 10, b-u 9 (ranks 0, 2, 1 against 2, 1, 0): rho = -0.5; fewer
  // than 3 speakers with parameters: NaN.
  const auto reversed = check_style_space(vectors, speaker_of_row, speakers, means, condition,
                                          {{"a", {0}}, {"b", {1}}, {"u", {10}}});
  EXPECT_NEAR(reversed.spearman, -0.5, 1e-12);
  const auto two = check_style_space(vectors, speaker_of_row, speakers, means, condition, {{"a", {0}}, {"b", {1}}});
  EXPECT_TRUE(std::isnan(two.spearman));
}

TEST(StyleSpace, ReadsTheGestureParametersOfStyleParamsCsv) {
  testing::TempDir dir;
  EXPECT_TRUE(read_gesture_style_parameters((dir / "absent.csv").string()).empty());
  const auto path = (dir / "style_params.csv").string();
  std::ofstream(path) << "speaker,condition,amplitude,stroke_duration,gesture_rate,dominant_hand,rest_height,elbow_out,"
                         "shoulder_tilt_deg,body_turn,sway_amplitude,sway_frequency,noise,body_scale,frame_offset_x,voice\n"
                         "syn_a,seen,0.5,0.4,0.3,left,0.7,0.6,-3,0.1,6.5,0.4,1.2,0.9,36.9,en+m3\n";
  const auto p = read_gesture_style_parameters(path);
  ASSERT_EQ(p.size(), 1u);
  const std::vector<double> want{0.5, 0.4, 0.3, 0.7, 0.6, -3, 0.1, 6.5, 0.4, 1.2, 0, 1, 0};
  EXPECT_EQ(p.at("syn_a"), want);  // framing and voice left out, the hand one-hot (right, left, both)
  std::ofstream(path) << "speaker,amplitude\nsyn_a,0.5\n";
  try {
    read_gesture_style_parameters(path);
    ADD_FAILURE() << "a file without the gesture columns was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stroke_duration"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
