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

// A study's pairs file (source, style, reference) reads here too, and a spreadsheet's capitals:
// such a header is not a pair. A style mix is no target speaker.
TEST(EvaluationPairsCsv, AStudysColumnNamesReadAsTheHeader) {
  testing::TempDir dir("zsm_pairs_csv");
  for (const char* header : {"reference,style,source", "Reference,Style,SOURCE"}) {
    const auto csv = read_evaluation_pairs_csv(write(dir, std::string(header) + "\n100002,spk1,100001\n100002,spk1*0.5+spk2*0.5,100001\n"));
    ASSERT_EQ(csv.rows.size(), 1u) << header;
    EXPECT_EQ(csv.rows[0].source_interval, "100001");
    EXPECT_EQ(csv.rows[0].target_speaker, "spk1");
    EXPECT_EQ(csv.rows[0].line, 2u);
    ASSERT_EQ(csv.bad_rows.size(), 1u);
    EXPECT_NE(csv.bad_rows[0].find(": line 3: the target \"spk1*0.5+spk2*0.5\" is a style mix or a vector, not one speaker"), std::string::npos)
        << csv.bad_rows[0];
  }
}

// pandas' to_csv: an unnamed index column, and float ids when the column had a gap. A counterfactual
// is the target's own style: a synthesize pairs file's style_scale other than 1 is a bad row.
TEST(EvaluationPairsCsv, PandasFloatIdsReadAndScaledStylesAreBadRows) {
  testing::TempDir dir("zsm_pairs_csv");
  const auto csv = read_evaluation_pairs_csv(
      write(dir, ",source,style,style_scale\n0,100001.0,spk1,1\n1,100002,spk1,\n2,100003,spk1,1.5\n3,100004,spk1,x\n"));
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].source_interval, "100001");
  EXPECT_EQ(csv.rows[1].source_interval, "100002");
  ASSERT_EQ(csv.bad_rows.size(), 2u);
  EXPECT_NE(csv.bad_rows[0].find(": line 4: style_scale \"1.5\" is not 1: evaluate measures transfer to the target speaker's own style"),
            std::string::npos)
      << csv.bad_rows[0];
  EXPECT_NE(csv.bad_rows[1].find(": line 5: style_scale \"x\" is not 1"), std::string::npos) << csv.bad_rows[1];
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
  EXPECT_NE(csv.bad_rows[0].find(": line 5:"), std::string::npos) << csv.bad_rows[0];
  EXPECT_NE(csv.bad_rows[1].find("maybe"), std::string::npos);
  EXPECT_NE(csv.bad_rows[2].find("repeats"), std::string::npos);
}

// The file-level refusals and the wording of a row without its pair are read_pairs_csv's
// (tests/storage/pairs_csv_test.cpp).
TEST(EvaluationPairsCsv, AFileWithoutAUsableHeaderIsAnInputErrorAndAShortRowABadRow) {
  testing::TempDir dir("zsm_pairs_csv");
  EXPECT_THROW(read_evaluation_pairs_csv((dir.path() / "none.csv").string()), InputError);
  EXPECT_THROW(read_evaluation_pairs_csv(write(dir, "source_interval,speaker\n1,a\n")), InputError);
  const auto csv = read_evaluation_pairs_csv(write(dir, "source_speaker,target_speaker,source_interval\n1,a,42\nb,c\n"));
  ASSERT_EQ(csv.rows.size(), 1u);
  ASSERT_EQ(csv.bad_rows.size(), 1u);
  EXPECT_NE(csv.bad_rows[0].find(": line 3: needs a source interval and a target speaker: the source interval is missing"), std::string::npos) << csv.bad_rows[0];
}

}  // namespace
}  // namespace zsm
