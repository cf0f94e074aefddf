#include "core/json_text.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

// A Latin-1 name (a CSV saved by a spreadsheet, an h5 attribute, a file name) in a report: the
// JSON is still written, the bad byte as U+FFFD, where dump() would throw and lose the output.
TEST(JsonText, BytesThatAreNotUtf8BecomeTheReplacementCharacter) {
  const nlohmann::json j = {{"speaker", "J\xfcrgen"}, {"n", 2}};
  EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);
  EXPECT_EQ(json_text(j), "{\"n\":2,\"speaker\":\"J\xef\xbf\xbdrgen\"}");
  EXPECT_EQ(nlohmann::json::parse(json_text(j, 2))["speaker"], "J\xef\xbf\xbdrgen");
  const nlohmann::ordered_json ordered = {{"z", "\xc3\xa9t\xc3\xa9"}, {"a", 1}};  // UTF-8 kept as it is, order too
  EXPECT_EQ(json_text(ordered), "{\"z\":\"\xc3\xa9t\xc3\xa9\",\"a\":1}");
}

}  // namespace
}  // namespace zsm
