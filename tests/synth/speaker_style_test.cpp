#include "synth/speaker_style.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "storage/intervals_csv.h"

namespace zsm::synth {
namespace {

TEST(SpeakerStyle, CountUnseenAndUniqueNames) {
  const auto styles = sample_speaker_styles(10, 3, 1);
  ASSERT_EQ(styles.size(), 10u);
  EXPECT_EQ(std::count_if(styles.begin(), styles.end(), [](const SpeakerStyle& s) { return s.unseen; }), 3);
  std::set<std::string> names;
  for (const auto& s : styles) names.insert(s.name);
  EXPECT_EQ(names.size(), 10u);
  // More speakers than name words still gives unique names.
  const auto many = sample_speaker_styles(60, 5, 2);
  std::set<std::string> many_names;
  for (const auto& s : many) many_names.insert(s.name);
  EXPECT_EQ(many_names.size(), 60u);
}

TEST(SpeakerStyle, SeedDecidesEverything) {
  const auto a = sample_speaker_styles(6, 2, 5), b = sample_speaker_styles(6, 2, 5), c = sample_speaker_styles(6, 2, 6);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(style_params_csv_row(a[i]), style_params_csv_row(b[i]));
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs |= style_params_csv_row(a[i]) != style_params_csv_row(c[i]);
  EXPECT_TRUE(differs);
}

TEST(SpeakerStyle, AmplitudesAndStrokesSpanTheirRanges) {
  const auto styles = sample_speaker_styles(10, 3, 1);
  double amin = 1e9, amax = 0, smin = 1e9, smax = 0;
  for (const auto& s : styles) {
    amin = std::min(amin, s.amplitude), amax = std::max(amax, s.amplitude);
    smin = std::min(smin, s.stroke_duration), smax = std::max(smax, s.stroke_duration);
  }
  EXPECT_GT(amax / amin, 2.5);  // style differences must be large
  EXPECT_GT(smax / smin, 2.0);
}

TEST(SpeakerStyle, CsvRowHasEveryHeaderColumn) {
  const auto styles = sample_speaker_styles(3, 1, 1);
  const auto header = split_csv_line(style_params_csv_header());
  for (const auto& s : styles) {
    const auto row = split_csv_line(style_params_csv_row(s));
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(row[0], s.name);
    EXPECT_EQ(row[1], s.unseen ? "unseen" : "seen");
    // The CSV is exact: parameters are kept at the precision written.
    EXPECT_DOUBLE_EQ(std::stod(row[2]), s.amplitude);
  }
}

}  // namespace
}  // namespace zsm::synth
