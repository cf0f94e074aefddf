// synthesize's pairs file (storage/synthesis_pairs_csv.h): its own columns and evaluate's, in any
// case, or evaluate's headerless layout; values trimmed, bad rows listed.
#include "storage/synthesis_pairs_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::string write(const testing::TempDir& dir, const std::string& text) {
  const auto p = (dir / "pairs.csv").string();
  std::ofstream(p) << text;
  return p;
}

TEST(SynthesisPairsCsv, ReadsItsOwnAndEvaluatesColumnsInAnyCase) {
  testing::TempDir dir;
  std::vector<std::string> problems;
  const auto own = read_synthesis_pairs_csv(write(dir, "Source,STYLE,Style_Scale\n 42 , ann*0.5+bob*0.5 , 1.5 \n43,ann,\n"), 1.0, problems);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(own[0].source, "42");
  EXPECT_EQ(own[0].style, "ann*0.5+bob*0.5");
  EXPECT_DOUBLE_EQ(own[0].scale, 1.5);
  EXPECT_DOUBLE_EQ(own[1].scale, 1.0);  // empty: the default
  const auto evaluates = read_synthesis_pairs_csv(write(dir, "source_interval,source_speaker,target_speaker,condition\n42,x,ann,seen\n"), 2.0, problems);
  ASSERT_EQ(evaluates.size(), 1u);
  EXPECT_EQ(evaluates[0].style, "ann");
  EXPECT_DOUBLE_EQ(evaluates[0].scale, 2.0);
  // pandas' to_csv: an unnamed index column, and float ids when the column had a gap.
  const auto pandas = read_synthesis_pairs_csv(write(dir, ",source,style\n0,42.0,ann\n"), 1.0, problems);
  ASSERT_EQ(pandas.size(), 1u);
  EXPECT_EQ(pandas[0].source, "42");
}

TEST(SynthesisPairsCsv, BadRowsAreListedAndBadFilesRefused) {
  testing::TempDir dir;
  std::vector<std::string> problems;
  const auto rows = read_synthesis_pairs_csv(write(dir, "source,style,style_scale\n42,,1\n43,ann,nan\n44,ann,2\n"), 1.0, problems);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].line, 4u);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("line 2: needs a source interval and a style: the style is empty"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("line 3: style_scale \"nan\" is not a finite number"), std::string::npos) << problems[1];
  EXPECT_THROW(read_synthesis_pairs_csv(write(dir, "source,style\n"), 1.0, problems), InputError);  // read_pairs_csv's
}

// A headerless file is evaluate's layout, source_interval,target_speaker[,condition]: the condition
// is no style scale, and a fourth field has no column.
TEST(SynthesisPairsCsv, AHeaderlessFileReadsAsEvaluatesPairs) {
  testing::TempDir dir;
  std::vector<std::string> problems;
  const auto rows = read_synthesis_pairs_csv(write(dir, "# evaluate's pairs\n42,ann\n43.0,bob,unseen\n44,cy,seen,2\n45,dee,0.5\n"), 1.5,
                                             problems);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2u);
  EXPECT_EQ(rows[0].source, "42");
  EXPECT_EQ(rows[0].style, "ann");
  EXPECT_EQ(rows[1].source, "43");
  EXPECT_EQ(rows[1].style, "bob");
  EXPECT_DOUBLE_EQ(rows[1].scale, 1.5);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("line 4: has 4 fields; without a header row"), std::string::npos) << problems[0];
  // A number where evaluate's layout has the condition was meant as a scale: said, not ignored.
  EXPECT_NE(problems[1].find("line 5: the third field \"0.5\" of a file without a header is a condition (seen or unseen); to give "
                             "a style scale, add the header source,style,style_scale"),
            std::string::npos)
      << problems[1];
}

// A bank vector (#42) as the first field is a style, not a comment.
TEST(SynthesisPairsCsv, ABankVectorStyleInTheFirstColumnIsNoComment) {
  testing::TempDir dir;
  std::vector<std::string> problems;
  const auto rows = read_synthesis_pairs_csv(write(dir, "style,source\n# a comment\n#7,42\nann,43\n"), 1.0, problems);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].style, "#7");
  EXPECT_EQ(rows[0].line, 3u);
  EXPECT_TRUE(problems.empty());
}

}  // namespace
}  // namespace zsm
