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
                         "iv-2,oliver,0 days 00:00:01.000000,0 days 00:00:02.000000,dev\n";
  const IntervalsCsv csv = read_intervals_csv(path);
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].interval_id, "iv-2");
  ASSERT_EQ(csv.bad_rows.size(), 1u);
  EXPECT_EQ(csv.bad_rows[0].rfind(path + ":2: start_time or end_time is not a time", 0), 0u) << csv.bad_rows[0];
}

}  // namespace
}  // namespace zsm
