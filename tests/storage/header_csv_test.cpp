#include "storage/header_csv.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

// A row of empty fields (",,,,": a spreadsheet's rows it once had) is a blank line, not a record.
TEST(HeaderCsv, RowsOfEmptyFieldsAreBlankLines) {
  testing::TempDir dir;
  const std::string path = (dir / "r.csv").string();
  std::ofstream(path) << "participant,stimulus,answer\nP1,p01,3\n,,\n , ,\n\nP2,p01,\n";
  const HeaderCsv csv = read_header_csv(path, "unreadable", "empty");
  ASSERT_EQ(csv.records.size(), 2u);
  EXPECT_EQ(csv.records[0].line, 2u);
  EXPECT_EQ(csv.records[1].line, 6u);
  EXPECT_EQ(csv.records[1].field(0), "P2");
}

// Column names match in any case, the first name given that the header has winning.
TEST(HeaderCsv, ColumnsAreFoundByNameInAnyCase) {
  HeaderCsv csv;
  csv.header = {"Timestamp", "Participant", "SESSION", "stimulus"};
  EXPECT_EQ(csv.column({"participant"}), 1);
  EXPECT_EQ(csv.column({"session"}), 2);
  EXPECT_EQ(csv.column({"Stimulus"}), 3);
  EXPECT_EQ(csv.column({"absent", "timestamp"}), 0);
  EXPECT_EQ(csv.column({"absent"}), -1);
}

// A field is a number only when the whole of it is one, and a finite one.
TEST(HeaderCsv, ParseFiniteDoubleTakesWholeFiniteFieldsOnly) {
  EXPECT_EQ(parse_finite_double("1.5"), 1.5);
  EXPECT_EQ(parse_finite_double("-2e3"), -2000.0);
  EXPECT_EQ(parse_finite_double("0"), 0.0);
  for (const char* bad : {"", "12abc", "1.5 ", "abc", "nan", "inf", "-inf", "1e999"})
    EXPECT_FALSE(parse_finite_double(bad).has_value()) << '"' << bad << '"';
}

}  // namespace
}  // namespace zsm
