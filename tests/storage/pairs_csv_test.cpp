// The pairs file as a table (storage/pairs_csv.h), which evaluate, study and synthesize all read it
// with: a header found by any of the pair columns' names, or none and evaluate's layout; comments
// and blank lines skipped; files without a readable row or a usable header refused with the line.
#include "storage/pairs_csv.h"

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

std::string refusal(const std::string& path) {
  try {
    read_pairs_csv(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    return e.problem();
  }
  ADD_FAILURE() << "read " << path;
  return "";
}

TEST(PairsCsv, AHeaderNamingAnyPairColumnIsFoundByNameInAnyCase) {
  testing::TempDir dir;
  for (const char* header : {"reference,style,source", "Reference,Style,SOURCE"}) {
    const auto t = read_pairs_csv(write(dir, std::string(header) + "\n 77 , seth , 42 \n"));
    EXPECT_TRUE(t.has_header);
    EXPECT_EQ(t.source, 2);
    EXPECT_EQ(t.target, 1);
    EXPECT_EQ(t.reference, 0);
    EXPECT_EQ(t.condition, -1);
    EXPECT_EQ(t.scale, -1);
    ASSERT_EQ(t.records.size(), 1u);
    EXPECT_EQ(t.records[0].line, 2u);
    EXPECT_EQ(t.records[0].fields, (std::vector<std::string>{"77", "seth", "42"}));  // trimmed
    EXPECT_EQ(t.layout_problem(t.records[0]), "");
  }
  const auto scaled = read_pairs_csv(write(dir, ",source,style,style_scale,condition,file\n0,42,ann,2,seen,a.h5\n"));
  EXPECT_EQ(scaled.scale, 3);
  EXPECT_EQ(scaled.condition, 4);
  EXPECT_EQ(scaled.layout_problem(scaled.records[0]), "");  // a header says what six fields are
}

// A field past the header's last column is what an unquoted comma inside a field makes (the
// columns after it shift): that row is refused, saying so; an empty one (a trailing comma) is not.
TEST(PairsCsv, ANonEmptyFieldPastTheHeadersColumnsIsALayoutProblem) {
  testing::TempDir dir;
  const auto t = read_pairs_csv(write(dir, "source_interval,target_speaker\n42,ann\n43,bob,\n44,Smith, John\n"));
  ASSERT_EQ(t.header_fields, 2u);
  ASSERT_EQ(t.records.size(), 3u);
  EXPECT_EQ(t.layout_problem(t.records[0]), "");
  EXPECT_EQ(t.layout_problem(t.records[1]), "");
  EXPECT_EQ(t.layout_problem(t.records[2]),
            "has 3 fields and the header names 2 columns (field 3 is \"John\"); a comma inside a field needs the field in "
            "double quotes");
  const auto quoted = read_pairs_csv(write(dir, "source_interval,target_speaker\n44,\"Smith, John\"\n"));
  EXPECT_EQ(quoted.layout_problem(quoted.records[0]), "");
}

TEST(PairsCsv, WithoutAHeaderTheColumnsAreSourceTargetCondition) {
  testing::TempDir dir;
  const auto t = read_pairs_csv(write(dir, "# made by hand\n\n42,ann\n43,bob,unseen,,\n44,cy,seen,extra\n"));
  EXPECT_FALSE(t.has_header);
  EXPECT_EQ(t.source, 0);
  EXPECT_EQ(t.target, 1);
  EXPECT_EQ(t.condition, 2);
  EXPECT_EQ(t.reference, -1);
  EXPECT_EQ(t.scale, -1);
  ASSERT_EQ(t.records.size(), 3u);
  EXPECT_EQ(t.records[0].line, 3u);
  EXPECT_EQ(t.layout_problem(t.records[1]), "");
  EXPECT_EQ(t.layout_problem(t.records[2]),
            "has 4 fields; without a header row a pairs file has source_interval,target_speaker[,condition] (add a header row to "
            "carry other columns)");
}

// One wording for a row without its pair, whichever command reads it ("target speaker" for evaluate
// and study, "style" for synthesize): a field past the row's end is missing, one that is there empty.
TEST(PairsCsv, ARowWithoutItsSourceOrTargetSaysWhichAndWhetherMissingOrEmpty) {
  testing::TempDir dir;
  // " , ,seen": both empty in a row that holds something; ",,," and " , " hold nothing at all
  // (what a spreadsheet saves for rows it once had): blank lines, skipped.
  const auto t = read_pairs_csv(write(dir, "42\n42,\n,ann\n , ,seen\n,,,\n , \n42,ann\n"));
  ASSERT_EQ(t.records.size(), 5u);
  const std::string needs = "needs a source interval and a target speaker: ";
  EXPECT_EQ(t.missing_pair_problem(t.records[0], "target speaker"), needs + "the target speaker is missing (the row has 1 field)");
  EXPECT_EQ(t.missing_pair_problem(t.records[1], "target speaker"), needs + "the target speaker is empty");
  EXPECT_EQ(t.missing_pair_problem(t.records[2], "style"), "needs a source interval and a style: the source interval is empty");
  EXPECT_EQ(t.missing_pair_problem(t.records[3], "target speaker"), needs + "both are empty");
  EXPECT_EQ(t.missing_pair_problem(t.records[4], "target speaker"), "");

  // With a header, the columns it names: here the source is the third field.
  const auto h = read_pairs_csv(write(dir, "speaker,target,source\nann,bob\n,bob,\n"));
  ASSERT_EQ(h.records.size(), 2u);
  EXPECT_EQ(h.missing_pair_problem(h.records[0], "target speaker"), needs + "the source interval is missing (the row has 2 fields)");
  EXPECT_EQ(h.missing_pair_problem(h.records[1], "target speaker"), needs + "the source interval is empty");
}

TEST(PairsCsv, FilesWithoutARowOrAUsableHeaderAreRefusedWithTheLine) {
  testing::TempDir dir;
  EXPECT_NE(refusal((dir / "none.csv").string()).find("cannot read the pairs file"), std::string::npos);
  EXPECT_EQ(refusal(dir.str()), "is a folder: give the pairs file (a CSV)");
  EXPECT_NE(refusal(write(dir, "")).find("the pairs file is empty"), std::string::npos);
  EXPECT_NE(refusal(write(dir, "# only a comment\n\n")).find("the pairs file is empty"), std::string::npos);
  EXPECT_EQ(refusal(write(dir, "source_interval,target_speaker\n")),
            "has a header and no pair (add rows with a source_interval and a target_speaker)");
  // One column under two of its names: which one was meant is not guessed.
  EXPECT_EQ(refusal(write(dir, "source_interval,style,target_speaker\n1,a,b\n")),
            "line 1: the header names the target speaker twice (style and target_speaker); keep one");
  // A header that names the target but not the source is a header, not the first pair.
  EXPECT_EQ(refusal(write(dir, "interval,target_speaker\n1,a\n")),
            "line 1: the header (interval,target_speaker) has no source_interval (or source) column; name the columns "
            "source_interval,target_speaker[,condition], or leave the header out");
  EXPECT_NE(refusal(write(dir, "# pairs\nsource,speaker\n1,a\n")).find("line 2: the header (source,speaker) has no target_speaker (or target, style) column"),
            std::string::npos);
  // A TSV, or a European spreadsheet's ';', is said as such, not read as one-field pairs.
  EXPECT_EQ(refusal(write(dir, "source_interval\ttarget_speaker\n1\ta\n")),
            "line 1 is one field; its fields are separated by tabs: a pairs file separates them with commas");
  EXPECT_NE(refusal(write(dir, "1;a\n")).find("line 1 is one field; its fields are separated by semicolons"), std::string::npos);
}

}  // namespace
}  // namespace zsm
