#include "core/text_columns.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

TEST(TextColumns, PadsByCharactersNotBytes) {
  EXPECT_EQ(utf8_code_points("Zo\xc3\xab Smith"), 9u);  // "Zoë Smith": 10 bytes
  EXPECT_EQ(padded_column("Zo\xc3\xab", 5), "Zo\xc3\xab  ");
  EXPECT_EQ(padded_column("bob", 5), "bob  ");
  EXPECT_EQ(padded_column("\xe7\x8e\x8b\xe8\x8a\xb3", 4), "\xe7\x8e\x8b\xe8\x8a\xb3  ");  // two CJK characters, 6 bytes
  EXPECT_EQ(padded_column("longer than", 4), "longer than");
  EXPECT_EQ(padded_column("", 2), "  ");
}

}  // namespace
}  // namespace zsm
