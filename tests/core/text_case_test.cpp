#include "core/text_case.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

TEST(TextCase, Utf8IsWellFormedTextOnly) {
  for (const char* good : {"", "oliver", "J\xc3\xbcrgen", "\xe2\x82\xac 5", "\xf0\x9f\x98\x80", "\xf4\x8f\xbf\xbf"})
    EXPECT_TRUE(is_utf8(good)) << good;
  for (const char* bad : {"J\xfcrgen",          // Latin-1
                          "\xc3",               // cut short
                          "\xe2\x82",           // cut short
                          "\xc0\xaf",           // overlong '/'
                          "\xe0\x80\xaf",       // overlong
                          "\xed\xa0\x80",       // a surrogate
                          "\xf4\x90\x80\x80",   // past U+10FFFF
                          "\x80", "\xff", "a\xc3(b"})
    EXPECT_FALSE(is_utf8(bad)) << bad;
}

TEST(TextCase, LowerCaseAndTrim) {
  EXPECT_EQ(to_lower_ascii("TRAIN Dev"), "train dev");
  EXPECT_EQ(trim_whitespace(" \t test \r\n"), "test");
  EXPECT_EQ(trim_whitespace("   "), "");
}

TEST(TextCase, WholeNumberIdsLoseAZeroFraction) {
  EXPECT_EQ(whole_number_id("102000.0"), "102000");
  EXPECT_EQ(whole_number_id("7.000"), "7");
  for (const char* kept : {"102000", "cmu0000025735", "102000.5", "102000.", ".0", "1.0.0", "-1.0", "1e5", "a.0", "12.0a", ""})
    EXPECT_EQ(whole_number_id(kept), kept) << kept;
}

TEST(TextCase, CountedAgreesWithItsNoun) {
  EXPECT_EQ(counted(1, "video"), "1 video");
  EXPECT_EQ(counted(0, "video"), "0 videos");
  EXPECT_EQ(counted(std::size_t{3}, "segment vector"), "3 segment vectors");
  EXPECT_EQ(counted(1, "stimulus", "stimuli"), "1 stimulus");
  EXPECT_EQ(counted(2u, "stimulus", "stimuli"), "2 stimuli");
}

}  // namespace
}  // namespace zsm
