// The interrupt guard's bookkeeping (the removal itself kills the process that receives the signal:
// tests/e2e/render_e2e_test.cpp interrupts a real render for that).
#include "core/removal_on_interrupt.h"

#include <gtest/gtest.h>

#include <signal.h>

#include "core/error.h"

namespace zsm {
namespace {

extern "C" void do_nothing(int) {}

TEST(RemovalOnInterrupt, OneGuardAtATimeAndTheEarlierHandlersComeBack) {
  struct sigaction mine{}, seen{};
  mine.sa_handler = do_nothing;
  sigemptyset(&mine.sa_mask);
  struct sigaction before{};
  ASSERT_EQ(::sigaction(SIGTERM, &mine, &before), 0);
  {
    const RemovalOnInterrupt guard("/tmp/zsm_guarded_file");
    ::sigaction(SIGTERM, nullptr, &seen);
    EXPECT_NE(seen.sa_handler, do_nothing);  // the guard's while it lives
    EXPECT_THROW(RemovalOnInterrupt("/tmp/another"), Error);
  }
  ::sigaction(SIGTERM, nullptr, &seen);
  EXPECT_EQ(seen.sa_handler, do_nothing);
  { const RemovalOnInterrupt again("/tmp/zsm_guarded_file"); }  // free again once the first is gone
  EXPECT_THROW(RemovalOnInterrupt(""), Error);
  ::sigaction(SIGTERM, &before, nullptr);
}

}  // namespace
}  // namespace zsm
