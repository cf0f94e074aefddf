#include "eval/evaluation_pairs_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::string write(const testing::TempDir& dir, const std::string& text) {
  const auto p = (dir.path() / "pairs.csv").string();
  std::ofstream(p) << text;
  return p;
}

TEST(EvaluationPairsCsv, ReadsTheCounterfactualsLayoutByColumnName) {
  testing::TempDir dir("zsm_pairs_csv");
  const auto p = write(dir,
                       "source_interval,source_speaker,target_speaker,condition,file\n"
                       "100001,spk0,spk1,seen,counterfactuals/100001__spk1.h5\n"
                       "100001,spk0,spk9,unseen,counterfactuals/100001__spk9.h5\n");
  const auto csv = read_evaluation_pairs_csv(p);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_TRUE(csv.bad_rows.empty());
  EXPECT_EQ(csv.rows[1].source_interval, "100001");
  EXPECT_EQ(csv.rows[1].target_speaker, "spk9");
  EXPECT_EQ(csv.rows[1].condition, TargetCondition::unseen);
  EXPECT_EQ(csv.rows[1].line, 3u);
}

TEST(EvaluationPairsCsv, HeaderlessRowsAndBadRowsAreListedNotFatal) {
  testing::TempDir dir("zsm_pairs_csv");
  const auto p = write(dir,
                       "# comment\n"
                       "a,x\n"
                       "\n"
                       "b,y,unseen\n"
                       "c\n"
                       "d,z,maybe\n"
                       "a,x\n");
  const auto csv = read_evaluation_pairs_csv(p);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_FALSE(csv.rows[0].condition.has_value());
  EXPECT_EQ(csv.rows[1].condition, TargetCondition::unseen);
  ASSERT_EQ(csv.bad_rows.size(), 3u);
  EXPECT_NE(csv.bad_rows[0].find(":5:"), std::string::npos) << csv.bad_rows[0];
  EXPECT_NE(csv.bad_rows[1].find("maybe"), std::string::npos);
  EXPECT_NE(csv.bad_rows[2].find("repeats"), std::string::npos);
}

TEST(EvaluationPairsCsv, MissingFileOrColumnIsAnInputError) {
  testing::TempDir dir("zsm_pairs_csv");
  EXPECT_THROW(read_evaluation_pairs_csv((dir.path() / "none.csv").string()), InputError);
  EXPECT_THROW(read_evaluation_pairs_csv(write(dir, "source_interval,speaker\n1,a\n")), InputError);
  EXPECT_THROW(read_evaluation_pairs_csv(write(dir, "")), InputError);
}

}  // namespace
}  // namespace zsm
