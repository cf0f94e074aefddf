#include "nodes/synthesized_interval.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <string>

namespace zsm {
namespace {

double read_back(const std::string& text) {
  double v = std::nan("");
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

TEST(SynthesisPairFileName, KeepsLettersOfEveryScriptAndMarksTheScale) {
  EXPECT_EQ(synthesis_pair_file_name("120145", "oliver", 1.0), "120145__oliver.h5");
  EXPECT_EQ(synthesis_pair_file_name("120145", "oliver*0.7+seth*0.3", 1.0), "120145__oliver_0.7_seth_0.3.h5");
  EXPECT_EQ(synthesis_pair_file_name("120145", "#42", 2.0), "120145___42__x2.h5");
  EXPECT_EQ(synthesis_pair_file_name("120145", "../x", -0.0), "120145__.._x__x0.h5");
  // Speakers in other scripts keep their names: they came out as the same run of _ before.
  EXPECT_EQ(synthesis_pair_file_name("raw1", "\xe7\x8e\x8b\xe4\xbc\x9f", 1.0), "raw1__\xe7\x8e\x8b\xe4\xbc\x9f.h5");  // 王伟
  EXPECT_NE(synthesis_pair_file_name("raw1", "\xe7\x8e\x8b\xe4\xbc\x9f", 1.0), synthesis_pair_file_name("raw1", "\xe6\x9d\x8e\xe5\xa8\x9c", 1.0));
  EXPECT_EQ(synthesis_pair_file_name("raw1", "Zo\xc3\xab Smith", 1.0), "raw1__Zo\xc3\xab_Smith.h5");
}

TEST(FormatStyleScale, IsTheShortestTextThatReadsBackExactly) {
  EXPECT_EQ(format_style_scale(1.0), "1");
  EXPECT_EQ(format_style_scale(0.7), "0.7");
  EXPECT_EQ(format_style_scale(-1.5), "-1.5");
  // Six significant digits would print both as "2": one file name, one provenance for two scales.
  EXPECT_EQ(format_style_scale(2.0000001), "2.0000001");
  EXPECT_NE(format_style_scale(2.0000001), format_style_scale(2.0));
  EXPECT_EQ(format_style_scale(100000.0), "100000");
  EXPECT_EQ(format_style_scale(0.0001), "0.0001");
  EXPECT_EQ(format_style_scale(1e30), "1e+30");
  for (const double v : {0.1, 1.0 / 3.0, 2.0000001, 1e30, 1e-7, 123456789.125, 100000.0, 0.0001, -3e-5})
    EXPECT_EQ(read_back(format_style_scale(v)), v) << format_style_scale(v);
}

}  // namespace
}  // namespace zsm
