#include "storage/header_csv.h"

#include <gtest/gtest.h>

#include <limits>

namespace zsm {
namespace {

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
