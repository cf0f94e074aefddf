// The study's pairs file: our columns, a corpus' eval_pairs.csv as is, and rows without a target.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "study/study_pairs.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(StudyPairs, ReadsEvalPairsAndOwnColumnsAndReportsBadRows) {
  testing::TempDir dir("zsm_study_pairs");
  const std::string eval = (dir / "eval_pairs.csv").string();
  std::ofstream(eval) << "source_interval,source_speaker,target_speaker,condition,file\n"
                         "100008,syn_dusky,syn_eager,seen,counterfactuals/100008__syn_eager.h5\r\n"
                         "100014,syn_dusky,,unseen,x.h5\n";
  std::vector<std::string> problems;
  const auto rows = read_study_pairs(eval, problems);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].source_id, "100008");
  EXPECT_EQ(rows[0].target_speaker, "syn_eager");
  EXPECT_EQ(rows[0].condition, "seen");
  EXPECT_EQ(rows[0].reference_id, "");
  EXPECT_EQ(rows[0].line, 2u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 3"), std::string::npos);

  const std::string own = (dir / "own.csv").string();
  std::ofstream(own) << "style,source,reference\nseth,42,77\nseth,42,78\n";  // the same pair again: left out
  problems.clear();
  const auto mine = read_study_pairs(own, problems);
  ASSERT_EQ(mine.size(), 1u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 3: repeats the pair of line 2 (42, seth): left out"), std::string::npos) << problems[0];
  problems.clear();
  EXPECT_EQ(mine[0].source_id, "42");
  EXPECT_EQ(mine[0].target_speaker, "seth");
  EXPECT_EQ(mine[0].reference_id, "77");
  EXPECT_TRUE(problems.empty());

  // Spaces around a value are not part of it; a misspelt condition or a style mix is a bad row.
  const std::string spaced = (dir / "spaced.csv").string();
  std::ofstream(spaced) << "source,target\n 42 , seth ,\n43,seth\n44,seth*0.5+ann*0.5\n";
  const std::string conditioned = (dir / "conditioned.csv").string();
  std::ofstream(conditioned) << "Source_Interval,Target_Speaker,Condition\n42,seth, Unseen \n43,seth,sen\n";
  problems.clear();
  const auto trimmed = read_study_pairs(spaced, problems);
  ASSERT_EQ(trimmed.size(), 2u);
  EXPECT_EQ(trimmed[0].source_id, "42");
  EXPECT_EQ(trimmed[0].target_speaker, "seth");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 4: the target \"seth*0.5+ann*0.5\" is a style mix or a vector, not one speaker"), std::string::npos)
      << problems[0];
  problems.clear();
  const auto with_condition = read_study_pairs(conditioned, problems);
  ASSERT_EQ(with_condition.size(), 1u);
  EXPECT_EQ(with_condition[0].condition, "unseen");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 3: condition \"sen\" is neither seen nor unseen"), std::string::npos) << problems[0];

  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "source,speaker\n1,a\n";
  EXPECT_THROW(read_study_pairs(bad, problems), InputError);  // read_pairs_csv's refusal
}

// evaluate's headerless pairs: source_interval,target_speaker[,condition], no Reference column.
TEST(StudyPairs, AHeaderlessFileReadsAsEvaluatesPairs) {
  testing::TempDir dir("zsm_study_pairs");
  const std::string path = (dir / "pairs.csv").string();
  std::ofstream(path) << "42,seth,Unseen\n43,seth\n44,seth,seen,77\n";
  std::vector<std::string> problems;
  const auto rows = read_study_pairs(path, problems);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 1u);
  EXPECT_EQ(rows[0].source_id, "42");
  EXPECT_EQ(rows[0].target_speaker, "seth");
  EXPECT_EQ(rows[0].condition, "unseen");
  EXPECT_EQ(rows[0].reference_id, "");
  EXPECT_EQ(rows[1].condition, "");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 3: has 4 fields; without a header row"), std::string::npos) << problems[0];
}

// A synthesize pairs file written by pandas: float ids read as whole numbers; a scaled style is not
// the target's own, which the Reference shows, so that row is left out with the reason.
TEST(StudyPairs, PandasFloatIdsReadAndScaledStylesAreLeftOut) {
  testing::TempDir dir("zsm_study_pairs");
  const std::string path = (dir / "pairs.csv").string();
  std::ofstream(path) << ",source,style,reference,style_scale\n0,42.0,seth,77.0,1.0\n1,43,seth,,2\n";
  std::vector<std::string> problems;
  const auto rows = read_study_pairs(path, problems);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].source_id, "42");
  EXPECT_EQ(rows[0].reference_id, "77");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("line 3: style_scale \"2\" is not 1: a study measures transfer"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace zsm
