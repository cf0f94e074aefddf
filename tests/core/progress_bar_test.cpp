#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/log.h"

namespace zsm {
namespace {

// Under ctest stderr is not a terminal: progress goes out as plain log lines. A fast run must not
// print a line per item; it prints the closing 100 % line once, even when finish() follows.
TEST(ProgressBar, PlainLogsOfAFastRunAreOneClosingLine) {
  ASSERT_FALSE(stderr_is_terminal());
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("ingest", 1000);
    for (int i = 0; i < 1000; ++i) bar.advance(1, "ok");
    bar.finish();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("ingest 1000/1000 (100%"), std::string::npos) << err;
}

TEST(ProgressBar, QuietLevelPrintsNothing) {
  set_log_level(LogLevel::kQuiet);
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("train", 3);
    bar.advance(3);
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  set_log_level(LogLevel::kInfo);
  EXPECT_EQ(err, "");
}

}  // namespace
}  // namespace zsm
