#include "storage/word_timings.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using testing::TempDir;
using testing::fixtures_dir;

void write_file(const std::string& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The pocketsphinx alignment's words, joined, are the fixture's transcript.
TEST(WordTimings, PocketsphinxAlignmentGivesTheTranscriptWords) {
  for (const char* name : {"librivox-0870", "librivox-0890"}) {
    const auto words = read_pocketsphinx_alignment(fixtures_dir() + "/audio/" + name + ".json");
    std::string joined;
    for (const auto& w : words) {
      if (!joined.empty()) joined += ' ';
      joined += w.word;
    }
    std::string transcript = read_file(fixtures_dir() + "/audio/" + name + ".txt");
    while (!transcript.empty() && (transcript.back() == '\n' || transcript.back() == ' ')) transcript.pop_back();
    while (!transcript.empty() && transcript.front() == ' ') transcript.erase(0, 1);
    EXPECT_EQ(joined, transcript) << name;
    for (std::size_t i = 1; i < words.size(); ++i) EXPECT_GE(words[i].start, words[i - 1].start);
  }
}

TEST(WordTimings, PocketsphinxTimesAreBeginAndBeginPlusDuration) {
  const auto words = read_pocketsphinx_alignment(fixtures_dir() + "/audio/librivox-0870.json");
  ASSERT_GE(words.size(), 3u);
  // Fixture: {"b":0.200,"d":0.170,"t":"and(2)"}, {"b":0.370,"d":0.260,"t":"mister"}.
  EXPECT_EQ(words[0].word, "and");
  EXPECT_DOUBLE_EQ(words[0].start, 0.2);
  EXPECT_NEAR(words[0].end, 0.37, 1e-12);
  EXPECT_EQ(words[1].word, "mister");
  EXPECT_DOUBLE_EQ(words[1].start, 0.37);
}

TEST(WordTimings, JsonLinesUtterancesAreConcatenated) {
  TempDir dir;
  const std::string p = (dir / "a.json").string();
  write_file(p, "{\"w\":[{\"t\":\"<s>\",\"b\":0,\"d\":0.1},{\"t\":\"hello\",\"b\":0.1,\"d\":0.3}]}\n"
                "{\"w\":[{\"t\":\"[NOISE]\",\"b\":0.5,\"d\":0.1},{\"t\":\"world(2)\",\"b\":0.6,\"d\":0.2}]}\n");
  const auto words = read_word_timings(p);
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[1].word, "world");
  EXPECT_NEAR(words[1].end, 0.8, 1e-12);
}

TEST(WordTimings, CsvByHeaderNames) {
  TempDir dir;
  const std::string p = (dir / "w.csv").string();
  write_file(p, "start,end,word,score\r\n0.1,0.4,hello,1\r\n0.45,0.5,<sil>,1\r\n0.5,0.9,world,1\r\n");
  const auto words = read_word_timings(p);
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].word, "hello");
  EXPECT_DOUBLE_EQ(words[0].start, 0.1);
  EXPECT_DOUBLE_EQ(words[1].end, 0.9);
}

// Word pieces count the words in the file's order: words out of time order are refused, not
// sorted (which would give a word another's pieces), in both formats.
TEST(WordTimings, WordsOutOfTimeOrderAreRefused) {
  TempDir dir;
  const std::string csv = (dir / "w.csv").string(), json = (dir / "w.json").string();
  write_file(csv, "word,start,end\nworld,0.5,0.9\n<sil>,0.9,1.0\nhello,0.1,0.4\n");
  // Two utterances, the second's first word early: named where it is in the file, silences counted.
  write_file(json, "[{\"w\":[{\"t\":\"world\",\"b\":0.5,\"d\":0.4}]},{\"w\":[{\"t\":\"<sil>\",\"b\":0.9,\"d\":0.1},"
                   "{\"t\":\"hello\",\"b\":0.1,\"d\":0.3}]}]");
  // The CSV's line numbers, the silence's line counted: line 4, not the second word.
  const std::vector<std::pair<std::string, std::string>> cases = {{csv, "line 4"}, {json, "utterance 2's w[1]"}};
  const std::vector<std::string> before = {"line 2", "utterance 1's w[0]"};
  // JSON Lines (one utterance per line): the line of the file.
  const std::string lines = (dir / "w_lines.json").string();
  write_file(lines, "{\"w\":[{\"t\":\"world\",\"b\":0.5,\"d\":0.4}]}\n\n{\"w\":[{\"t\":\"hello\",\"b\":0.1,\"d\":0.3}]}\n");
  try {
    read_word_timings(lines);
    ADD_FAILURE() << "JSON Lines out of order accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("line 3's w[0] (\"hello\") starts at 0.100 s, before 0.500 s for the word before it, line 1's w[0]"),
              std::string::npos)
        << e.problem();
  }
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& [path, where] = cases[k];
    try {
      read_word_timings(path);
      ADD_FAILURE() << path << ": words out of order accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path);
      EXPECT_EQ(e.problem(), where + " (\"hello\") starts at 0.100 s, before 0.500 s for the word before it, " + before[k] +
                                 " (\"world\"): list the words in time order (word pieces' word_index counts them in the file's order)");
    }
  }
}

TEST(WordTimings, BadFilesNameFileAndLine) {
  TempDir dir;
  const std::string csv = (dir / "bad.csv").string();
  write_file(csv, "word,start,end\nhello,0.1,0.4\nworld,0.9,zero\n");
  try {
    read_word_timings(csv);
    FAIL() << "bad time accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), csv);
    EXPECT_NE(e.problem().find("line 3"), std::string::npos) << e.what();
  }
  write_file(csv, "token,begin\nhello,0.1\n");
  EXPECT_THROW(read_word_timings(csv), InputError);
  const std::string json = (dir / "bad.json").string();
  write_file(json, "{\"w\": [ {\"t\": \"a\", \"b\": 0.1 ");
  EXPECT_THROW(read_word_timings(json), InputError);
  write_file(json, "{\"words\": []}");
  EXPECT_THROW(read_word_timings(json), InputError);
  EXPECT_THROW(read_word_timings((dir / "w.txt").string()), InputError);
  EXPECT_THROW(read_word_timings((dir / "absent.csv").string()), InputError);
}

TEST(WordTimings, VariantsAndFillers) {
  EXPECT_EQ(strip_pronunciation_variant("to(3)"), "to");
  EXPECT_EQ(strip_pronunciation_variant("(2)"), "(2)");
  EXPECT_EQ(strip_pronunciation_variant("f(x)"), "f(x)");
  EXPECT_TRUE(is_silence_or_filler("<sil>"));
  EXPECT_TRUE(is_silence_or_filler("++UH++"));
  EXPECT_FALSE(is_silence_or_filler("silence"));
}

}  // namespace
}  // namespace zsm
