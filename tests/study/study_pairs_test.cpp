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

  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "source,speaker\n1,a\n";
  EXPECT_THROW(read_study_pairs(bad, problems), InputError);
  EXPECT_THROW(read_study_pairs((dir / "none.csv").string(), problems), InputError);
}

}  // namespace
}  // namespace zsm
