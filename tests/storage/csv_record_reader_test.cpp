#include "storage/csv_record_reader.h"

#include <gtest/gtest.h>

#include <sstream>
#include <utility>

#include "storage/intervals_csv.h"

namespace zsm {
namespace {

std::vector<std::pair<std::size_t, std::string>> records_of(const std::string& text) {
  std::istringstream in(text);
  CsvRecordReader reader(in);
  std::vector<std::pair<std::size_t, std::string>> out;
  for (std::string r; reader.next(r);) out.emplace_back(reader.line(), r);
  return out;
}

TEST(CsvRecordReader, DropsTheByteOrderMarkAndCarriageReturns) {
  const auto r = records_of("\xEF\xBB\xBFvideo,dataset\r\na.mp4,test\r\n");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(split_csv_line(r[0].second), (std::vector<std::string>{"video", "dataset"}));
  EXPECT_EQ(r[1], (std::pair<std::size_t, std::string>{2, "a.mp4,test"}));
}

// Excel's "CSV (Macintosh)" and classic Mac OS end lines in a lone CR; mixed endings read too.
TEST(CsvRecordReader, ALoneCarriageReturnEndsALine) {
  const auto r = records_of("source,style\r120145,oliver\r120146,seth\r\n120147,amy\n\"a\rb\",x");
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0], (std::pair<std::size_t, std::string>{1, "source,style"}));
  EXPECT_EQ(r[1], (std::pair<std::size_t, std::string>{2, "120145,oliver"}));
  EXPECT_EQ(r[2], (std::pair<std::size_t, std::string>{3, "120146,seth"}));
  EXPECT_EQ(r[3], (std::pair<std::size_t, std::string>{4, "120147,amy"}));
  EXPECT_EQ(r[4].first, 5u);  // a quoted field spanning the CR is one record
  EXPECT_EQ(split_csv_line(r[4].second), (std::vector<std::string>{"a\nb", "x"}));
}

// UTF-16 with a byte-order mark, both byte orders (Python's "a,b".encode('utf-16') is little-endian):
// the UTF-8 text it stands for, a letter outside the BMP (a surrogate pair) included.
TEST(CsvRecordReader, Utf16WithAByteOrderMarkReadsAsUtf8) {
  const std::string utf8 = "speaker,id\r\nJos\xC3\xA9 \xF0\x9F\x98\x80,42\r\n";  // José and U+1F600
  const std::u16string units = u"speaker,id\r\nJos\u00e9 \U0001F600,42\r\n";
  for (const bool little : {true, false}) {
    std::string bytes = little ? "\xFF\xFE" : "\xFE\xFF";
    for (const char16_t u : units) {
      const char lo = static_cast<char>(u & 0xFF), hi = static_cast<char>(u >> 8);
      bytes += little ? std::string{lo, hi} : std::string{hi, lo};
    }
    const auto r = records_of(bytes);
    ASSERT_EQ(r.size(), 2u) << little;
    EXPECT_EQ(r[0].second, "speaker,id");
    EXPECT_EQ(r[1].second + "\r\n", utf8.substr(utf8.find("Jos")));
  }
  // An unpaired surrogate and a last odd byte are replacement characters, not dropped text.
  EXPECT_EQ(records_of(std::string("\xFF\xFE" "a\0\x00\xD8" "b\0" "c", 9)).at(0).second, "a\xEF\xBF\xBD" "b\xEF\xBF\xBD");
}

TEST(CsvRecordReader, AQuotedLineBreakStaysInItsField) {
  const auto r = records_of("id,note,split\n1,\"two\r\nlines, and \"\"quotes\"\"\",train\n2,plain,dev\n\n3,x,test");
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(split_csv_line(r[1].second), (std::vector<std::string>{"1", "two\nlines, and \"quotes\"", "train"}));
  EXPECT_EQ(r[2], (std::pair<std::size_t, std::string>{4, "2,plain,dev"}));  // line numbers count physical lines
  EXPECT_EQ(r[3], (std::pair<std::size_t, std::string>{5, ""}));
  EXPECT_EQ(r[4], (std::pair<std::size_t, std::string>{6, "3,x,test"}));
}

// A quote inside a field is text, as Python's csv module reads it: a # comment or a 5" screen
// neither opens a field nor joins the lines after it.
TEST(CsvRecordReader, AQuoteInsideAFieldIsText) {
  const auto r = records_of("a,b\n# 5\" screen\n1,5\" screen\n2,x\n");
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1], (std::pair<std::size_t, std::string>{2, "# 5\" screen"}));
  EXPECT_EQ(split_csv_line(r[2].second), (std::vector<std::string>{"1", "5\" screen"}));
  EXPECT_EQ(r[3], (std::pair<std::size_t, std::string>{4, "2,x"}));
  EXPECT_EQ(split_csv_line("\"ab\"cd,e\"f\"\"g,\"\""), (std::vector<std::string>{"abcd", "e\"f\"\"g", ""}));
}

TEST(CsvRecordReader, AQuoteNeverClosedCostsOnlyItsLine) {
  const auto r = records_of("a,b\n1,\"oops\n2,fine\n3,fine\n");
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1], (std::pair<std::size_t, std::string>{2, "1,\"oops"}));
  EXPECT_EQ(r[2], (std::pair<std::size_t, std::string>{3, "2,fine"}));
  EXPECT_EQ(r[3], (std::pair<std::size_t, std::string>{4, "3,fine"}));
  EXPECT_TRUE(records_of("").empty());
  // Two of them: the first quoted field runs to the second's quote, which closes it (what any
  // RFC 4180 reader does); the rows after are read.
  const auto two = records_of("a,b\n1,\"oops\n2,fine\n3,\"again\n4,fine\n");
  ASSERT_EQ(two.size(), 3u);
  EXPECT_EQ(two[1].first, 2u);
  EXPECT_EQ(two[2], (std::pair<std::size_t, std::string>{5, "4,fine"}));
}

}  // namespace
}  // namespace zsm
