#include "text/word_piece_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/error.h"
#include "storage/word_timings.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

WordPieces pieces_with(const std::vector<std::int64_t>& word_index, std::size_t dim) {
  WordPieces p;
  p.word_index = word_index;
  p.vectors = Array2D<float>(word_index.size(), dim, 0.0f);
  for (std::size_t k = 0; k < word_index.size(); ++k) {
    p.token_ids.push_back(static_cast<std::int64_t>(1000 + k));
    for (std::size_t d = 0; d < dim; ++d) p.vectors.at(k, d) = static_cast<float>(k + 1) + 0.01f * static_cast<float>(d);
  }
  return p;
}

// Worked by hand at 15 fps: "hello" 0.2 s -> frame 3, "world" 0.5 s -> frame 7, "again" 1.0 s ->
// frame 15, ends at 1.3 s -> frame 19.5, so it spans up to frame 20.
// hello [3, 7): one piece. world [7, 15): 8 frames over 3 pieces = 2, 2, 4. again [15, 20): no piece.
TEST(WordPieceAlignment, HandWorkedExample) {
  const std::vector<WordTiming> words = {{"hello", 0.2, 0.5}, {"world", 0.5, 0.9}, {"again", 1.0, 1.3}};
  const auto p = pieces_with({0, 1, 1, 1}, 4);
  const auto a = align_word_pieces(words, p, 25, 15.0);
  const std::vector<std::int64_t> expected = {0, 0, 0, 1000, 1000, 1000, 1000, 1001, 1001, 1002, 1002, 1003, 1003,
                                              1003, 1003, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(a.tokens, expected);
  ASSERT_EQ(a.bert.rows, 25u);
  ASSERT_EQ(a.bert.cols, 4u);
  EXPECT_FLOAT_EQ(a.bert.at(2, 0), 0.0f);
  EXPECT_FLOAT_EQ(a.bert.at(3, 1), 1.01f);
  EXPECT_FLOAT_EQ(a.bert.at(10, 2), 3.02f);
  EXPECT_FLOAT_EQ(a.bert.at(14, 3), 4.03f);
  EXPECT_FLOAT_EQ(a.bert.at(16, 0), 0.0f);
  EXPECT_EQ(a.words_aligned, 2u);
}

TEST(WordPieceAlignment, MorePiecesThanFramesGiveTheFramesToTheLastPiece) {
  const std::vector<WordTiming> words = {{"a", 0.0, 0.1}, {"b", 0.1, 0.2}};  // a: [0, 1), b: [1, 3)
  const auto a = align_word_pieces(words, pieces_with({0, 0, 0, 1}, 2), 5, 15.0);
  EXPECT_EQ(a.tokens, (std::vector<std::int64_t>{1002, 1003, 1003, 0, 0}));
}

TEST(WordPieceAlignment, WordsPastTheEndAreCut) {
  const std::vector<WordTiming> words = {{"a", 0.0, 0.1}, {"b", 0.1, 5.0}};
  const auto a = align_word_pieces(words, pieces_with({0, 1}, 1), 4, 15.0);
  EXPECT_EQ(a.tokens, (std::vector<std::int64_t>{1000, 1001, 1001, 1001}));
}

// The fixture's alignment, with word pieces made up here: words of six letters or more are two
// pieces. Checks each frame against the rule applied word by word.
TEST(WordPieceAlignment, LibrivoxAlignmentFollowsThePatsRule) {
  const auto words = read_word_timings(testing::fixtures_dir() + "/audio/librivox-0870.json");
  ASSERT_EQ(words.size(), 22u);
  std::vector<std::int64_t> word_index;
  for (std::size_t w = 0; w < words.size(); ++w) {
    word_index.push_back(static_cast<std::int64_t>(w));
    if (words[w].word.size() >= 6) word_index.push_back(static_cast<std::int64_t>(w));
  }
  const auto p = pieces_with(word_index, 768);
  const std::size_t T = 107;  // 7.1 s at 15 fps
  const auto a = align_word_pieces(words, p, T, 15.0);
  ASSERT_EQ(a.tokens.size(), T);
  ASSERT_EQ(a.bert.rows, T);
  EXPECT_EQ(a.words_aligned, words.size());
  std::size_t piece = 0;
  for (std::size_t w = 0; w < words.size(); ++w) {
    const auto first = static_cast<std::size_t>(std::floor(words[w].start * 15.0 + 1e-9));
    const auto end = w + 1 < words.size() ? static_cast<std::size_t>(std::floor(words[w + 1].start * 15.0 + 1e-9))
                                          : static_cast<std::size_t>(std::ceil(words[w].end * 15.0 - 1e-9));
    const std::size_t n = end - first;
    const bool two = words[w].word.size() >= 6;
    const std::size_t first_piece_frames = two ? n / 2 : n;
    for (std::size_t f = first; f < end; ++f) {
      const std::size_t k = (two && f >= first + first_piece_frames) ? piece + 1 : piece;
      ASSERT_EQ(a.tokens[f], static_cast<std::int64_t>(1000 + k)) << "word " << words[w].word << " frame " << f;
      ASSERT_FLOAT_EQ(a.bert.at(f, 767), static_cast<float>(k + 1) + 7.67f);
    }
    piece += two ? 2 : 1;
  }
  // "and" starts at 0.2 s: frames 0, 1, 2 are before any word.
  EXPECT_EQ(a.tokens[0], kPaddingTokenId);
  EXPECT_EQ(a.tokens[2], kPaddingTokenId);
  EXPECT_NE(a.tokens[3], kPaddingTokenId);
}

TEST(WordPieceAlignment, InconsistentPiecesAreExplained) {
  const std::vector<WordTiming> words = {{"a", 0.0, 0.1}, {"b", 0.1, 0.2}};
  auto p = pieces_with({0, 1}, 3);
  p.token_ids.pop_back();
  EXPECT_NE(check_word_pieces(p, 2).find("token ids have 1 entries but the vectors have 2 rows"), std::string::npos);
  EXPECT_THROW(align_word_pieces(words, p, 3, 15.0), std::invalid_argument);
  EXPECT_NE(check_word_pieces(pieces_with({0, 2}, 3), 2).find("the word timings have 2 words"), std::string::npos);
  EXPECT_NE(check_word_pieces(pieces_with({1, 0}, 3), 2).find("transcript order"), std::string::npos);
  EXPECT_EQ(check_word_pieces(pieces_with({0, 0, 1}, 3), 2), "");
  // A timed word without a piece would be a stretch of frames without text, catalogued as text.
  EXPECT_EQ(check_word_pieces(pieces_with({0, 0, 2}, 3), 3), "");  // aligned, word 1 without text
  EXPECT_EQ(words_without_pieces_problem(pieces_with({0, 0, 2}, 3), 3),
            "word 1 has no word piece (word piece 2 belongs to word 2): every timed word has at least one");
  EXPECT_EQ(words_without_pieces_problem(pieces_with({0, 0, 0}, 3), 3),
            "the word pieces end at word 0 but the word timings have 3 words: every timed word has at least one piece");
  EXPECT_EQ(words_without_pieces_problem(pieces_with({}, 3), 3), "it lists no word piece for the 3 timed words");
  EXPECT_EQ(words_without_pieces_problem(pieces_with({0, 1, 1, 2}, 3), 3), "");
}

TEST(WordPieceAlignment, WordPiecesCsv) {
  testing::TempDir dir;
  const std::string path = (dir / "clip.word_pieces.csv").string();
  {
    std::ofstream out(path);
    out << "piece,word_index\nand,0\ndash,3\n##wood,3\n\",\",4\n";
  }
  EXPECT_EQ(read_word_piece_word_index_csv(path), (std::vector<std::int64_t>{0, 3, 3, 4}));
  {
    std::ofstream out(path);
    out << "piece,word_index\nand,zero\n";
  }
  try {
    read_word_piece_word_index_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("line 2"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << "piece,word\nand,0\n";
  }
  EXPECT_THROW(read_word_piece_word_index_csv(path), InputError);
}

}  // namespace
}  // namespace zsm
