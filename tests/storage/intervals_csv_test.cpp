// cmu_intervals_df.csv reading (storage/intervals_csv.h): the cases the fuzz target found.
#include "storage/intervals_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

// Found by fuzz/intervals_csv_fuzz.cpp: sscanf's %lf reads "7.7e50000" as infinity (and "inf",
// "nan" as themselves), so a damaged Timedelta became an infinite or NaN start time that the
// reader accepted as a row. Such a time is not a time: the row is a bad row naming its line.
TEST(IntervalsCsv, ATimedeltaThatIsNotFiniteIsABadRowNotAnInfiniteTime) {
  EXPECT_FALSE(parse_timedelta_seconds("0 days 00:00:07.7e50000"));
  EXPECT_FALSE(parse_timedelta_seconds("0 days 00:00:inf"));
  EXPECT_FALSE(parse_timedelta_seconds("0 days 00:00:nan"));
  EXPECT_FALSE(parse_timedelta_seconds("1:02:inf"));
  EXPECT_FALSE(parse_timedelta_seconds("inf"));
  EXPECT_DOUBLE_EQ(*parse_timedelta_seconds("0 days 00:00:07.750000"), 7.75);
  EXPECT_DOUBLE_EQ(*parse_timedelta_seconds("1:02:03.5"), 3723.5);

  testing::TempDir dir;
  const auto path = (dir / "cmu_intervals_df.csv").string();
  std::ofstream(path) << "interval_id,speaker,start_time,end_time,dataset\n"
                         "iv-1,oliver,0 days 00:00:07.7e50000,0 days 00:00:20.250000,train\n"
                         "iv-2,oliver,0 days 00:00:01.000000,0 days 00:00:02.000000,dev\n"
                         ",,,,\n";  // a spreadsheet's leftover row: a blank line
  const IntervalsCsv csv = read_intervals_csv(path);
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].interval_id, "iv-2");
  ASSERT_EQ(csv.bad_rows.size(), 1u);
  EXPECT_EQ(csv.bad_rows[0].rfind(path + ":2: start_time or end_time is not a time", 0), 0u) << csv.bad_rows[0];
}

// What pandas (encoding="utf-8-sig") and Excel write: a byte-order mark, CRLF, a quoted field
// across a line break. dataset values are train, dev or test in any case; anything else (a typo,
// pandas' empty NaN) is a bad row naming its line, not a split no job reads. A name that is not
// UTF-8 (a Latin-1 export) is a bad row too: checkpoints, banks and --json hold names as JSON.
TEST(IntervalsCsv, ReadsSpreadsheetExportsAndRefusesUnknownSplits) {
  testing::TempDir dir;
  const auto path = (dir / "cmu_intervals_df.csv").string();
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF,interval_id, speaker,start_time,end_time,video_link,dataset\r\n"
                                           "0,iv-1,oliver,1.0,2.0,\"https://x/a\r\nb\",TRAIN\r\n"
                                           "1,iv-2,oliver,1.0,2.0,,banana\r\n"
                                           "2,iv-3,oliver,1.0,2.0,,\r\n"
                                           "3,iv-4,oliver,1.0,2.0,, test \r\n"
                                           "4,iv-5,J\xfcrgen,1.0,2.0,,train\r\n";
  const IntervalsCsv csv = read_intervals_csv(path);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].interval_id, "iv-1");
  EXPECT_EQ(csv.rows[0].speaker, "oliver");
  EXPECT_EQ(csv.rows[0].split, "train");
  EXPECT_EQ(csv.rows[0].video_link, "https://x/a\nb");
  EXPECT_EQ(csv.rows[1].interval_id, "iv-4");
  EXPECT_EQ(csv.rows[1].split, "test");
  EXPECT_EQ(csv.rows[1].line, 6u);
  ASSERT_EQ(csv.bad_rows.size(), 3u);
  EXPECT_EQ(csv.bad_rows[0], path + ":4: dataset 'banana' is not train, dev or test");
  EXPECT_EQ(csv.bad_rows[1], path + ":5: dataset '' is not train, dev or test");
  EXPECT_EQ(csv.bad_rows[2], path + ":7: interval_id or speaker is not UTF-8 text (save the CSV as UTF-8)");
}

// pandas writes a numeric id column that has a gap as floats: the file is still 120145.h5.
TEST(IntervalsCsv, AnIdWrittenAsAFloatIsTheWholeNumber) {
  testing::TempDir dir;
  const auto path = (dir / "cmu_intervals_df.csv").string();
  std::ofstream(path) << ",interval_id,speaker,start_time,end_time,dataset\n"
                         "0,120145.0,oliver,1.0,2.0,train\n"
                         "1, cmu0000025735 ,oliver,1.0,2.0,dev\n";
  const IntervalsCsv csv = read_intervals_csv(path);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].interval_id, "120145");
  EXPECT_EQ(csv.rows[1].interval_id, "cmu0000025735");
}

}  // namespace
}  // namespace zsm
