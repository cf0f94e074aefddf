#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/log.h"

namespace zsm {
namespace {

std::size_t count(const std::string& s, char c) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), c)); }

// Plain log lines (a pipe, ctest): a fast run must not print a line per item; it prints the
// closing 100 % line once, even when finish() follows.
TEST(ProgressBar, PlainLinesOfAFastRunAreOneClosingLine) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("ingest", 1000, ProgressBar::Style::kPlainLines);
    for (int i = 0; i < 1000; ++i) bar.advance(1, "ok");
    bar.finish();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(err, '\n'), 1u) << err;
  EXPECT_EQ(count(err, '\r'), 0u) << err;
  EXPECT_NE(err.find("ingest 1000/1000 (100%"), std::string::npos) << err;
}

// On a terminal the bar is redrawn in place (carriage return, erase to end of line), at most
// every 100 ms and always at the end, and the line is closed once.
TEST(ProgressBar, OnATerminalTheBarIsRedrawnInPlaceAndClosedOnce) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("train", 4, ProgressBar::Style::kTerminal);
    for (int i = 0; i < 4; ++i) bar.advance(1, "loss 0.5");
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(err, '\n'), 1u) << err;
  EXPECT_GE(count(err, '\r'), 2u) << err;  // the first draw and the closing one at least
  const auto last = err.rfind('\r');
  ASSERT_NE(last, std::string::npos);
  const std::string closing = err.substr(last);
  EXPECT_NE(closing.find("[##############################] 4/4 100%"), std::string::npos) << closing;
  EXPECT_NE(closing.find("loss 0.5\x1b[K\n"), std::string::npos) << closing;
}

TEST(ProgressBar, QuietLevelPrintsNothingInEitherStyle) {
  set_log_level(LogLevel::kQuiet);
  for (const auto style : {ProgressBar::Style::kTerminal, ProgressBar::Style::kPlainLines}) {
    ::testing::internal::CaptureStderr();
    {
      ProgressBar bar("train", 3, style);
      bar.advance(3);
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
  set_log_level(LogLevel::kInfo);
}

}  // namespace
}  // namespace zsm
