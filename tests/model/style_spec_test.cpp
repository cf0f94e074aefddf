// Style specs (model/style_spec.h): parsing, mixing through a lookup, scaling; no bank needed.
#include <gtest/gtest.h>

#include <cmath>

#include <map>

#include "core/error.h"
#include "model/style_spec.h"

namespace zsm {
namespace {

std::vector<float> lookup(const StyleSpecTerm& t) {
  static const std::map<std::string, std::vector<float>> speakers = {{"oliver", {1, 0}}, {"seth", {0, 1}}, {"lec_cosmic|mirror", {2, 2}}};
  if (t.is_vector_id) {
    if (t.vector_id == 42) return {4, 8};
    throw Error("no vector #" + std::to_string(t.vector_id));
  }
  auto it = speakers.find(t.speaker);
  if (it == speakers.end()) throw Error("no speaker " + t.speaker);
  return it->second;
}

TEST(StyleSpec, ParsesSpeakersVectorIdsAndWeightedMixes) {
  auto s = parse_style_spec("oliver");
  ASSERT_EQ(s.terms.size(), 1u);
  EXPECT_EQ(s.terms[0].speaker, "oliver");
  EXPECT_EQ(s.terms[0].weight, 1.0);
  s = parse_style_spec("#42");
  ASSERT_EQ(s.terms.size(), 1u);
  EXPECT_TRUE(s.terms[0].is_vector_id);
  EXPECT_EQ(s.terms[0].vector_id, 42);
  s = parse_style_spec(" oliver * 0.7 + seth*0.3 ");
  ASSERT_EQ(s.terms.size(), 2u);
  EXPECT_EQ(s.terms[1].speaker, "seth");
  EXPECT_DOUBLE_EQ(s.terms[0].weight, 0.7);
  EXPECT_EQ(s.terms[0].text(), "oliver*0.7");
  EXPECT_EQ(parse_style_spec("lec_cosmic|mirror").terms[0].speaker, "lec_cosmic|mirror");
}

TEST(StyleSpec, BadSpecsSayWhatIsWrong) {
  for (const std::string bad : {"", "  ", "oliver+", "+seth", "oliver*", "oliver*x", "oliver*0", "oliver*-1", "#", "#x1", "*0.5"}) {
    try {
      parse_style_spec(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("style spec"), std::string::npos) << e.what();
    }
  }
}

TEST(StyleSpec, MixNormalisesTheWeights) {
  const auto a = mix_style(parse_style_spec("oliver*0.7+seth*0.3"), lookup);
  EXPECT_NEAR(a[0], 0.7f, 1e-6);
  EXPECT_NEAR(a[1], 0.3f, 1e-6);
  EXPECT_EQ(mix_style(parse_style_spec("oliver*7+seth*3"), lookup), a);
  const auto half = mix_style(parse_style_spec("oliver+seth"), lookup);
  EXPECT_NEAR(half[0], 0.5f, 1e-6);
  EXPECT_EQ(mix_style(parse_style_spec("oliver*5"), lookup), (std::vector<float>{1, 0}));
  EXPECT_EQ(mix_style(parse_style_spec("#42"), lookup), (std::vector<float>{4, 8}));
  EXPECT_THROW(mix_style(parse_style_spec("oliver+nobody"), lookup), Error);
  // Weights whose sum overflows a double are still the same mix (relative to the largest).
  EXPECT_EQ(mix_style(parse_style_spec("oliver*1e308+seth*1e308"), lookup), half);
}

TEST(StyleSpec, ScaleMovesAwayFromTheMean) {
  const std::vector<float> mean = {1, 1}, style = {2, 0};
  EXPECT_EQ(scale_style(style, mean, 1.0), style);
  EXPECT_EQ(scale_style(style, mean, 0.0), mean);
  EXPECT_EQ(scale_style(style, mean, 2.0), (std::vector<float>{3, -1}));
  EXPECT_EQ(scale_style(style, mean, -1.0), (std::vector<float>{0, 2}));
  EXPECT_THROW(scale_style(style, {1}, 2.0), Error);
  // A scale that is not finite, or so large the style overflows a float, gives no style at all
  // (it gave a file of NaN poses).
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e300}) EXPECT_THROW(scale_style(style, mean, bad), Error) << bad;
  EXPECT_EQ(scale_style(style, mean, 1e6)[0], 1e6f + 1);
}

}  // namespace
}  // namespace zsm
