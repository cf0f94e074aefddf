#include "nodes/raw_text_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;

// A job whose word timings are the librivox-0870 alignment (22 words) and, when `pieces` > 0,
// word-piece files of that many pieces (piece p belongs to word p / 2, so 44 pieces fit).
RawVideoJob librivox_job(const TempDir& tmp, std::size_t pieces) {
  RawVideoJob j;
  j.video_path = (tmp / "reader.mp4").string();
  j.word_timings_path = (tmp / "reader.words.json").string();
  fs::copy_file(fixtures_dir() + "/audio/librivox-0870.json", j.word_timings_path, fs::copy_options::overwrite_existing);
  if (pieces == 0) return j;
  j.bert_path = (tmp / "reader.bert.npy").string();
  j.tokens_path = (tmp / "reader.tokens.npy").string();
  j.word_pieces_path = (tmp / "reader.word_pieces.csv").string();
  std::vector<float> v(pieces * 768);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 997) / 997.0f;
  write_npy_f32(j.bert_path, pieces, 768, v);
  std::vector<std::int64_t> ids;
  std::string csv = "piece,word_index\n";
  for (std::size_t p = 0; p < pieces; ++p) {
    ids.push_back(static_cast<std::int64_t>(2000 + p));
    csv += 'p';
    csv += std::to_string(p);
    csv += ',';
    csv += std::to_string(p / 2);
    csv += '\n';
  }
  write_npy_int64(j.tokens_path, ids);
  write_text_file(j.word_pieces_path, csv);
  return j;
}

TEST(RawTextNode, ReadsWordTimingsAndWordPiecesThatFit) {
  TempDir tmp;
  const RawText t = RawTextNode{}(librivox_job(tmp, 44));
  ASSERT_TRUE(t.status.ok()) << t.status.reason();
  EXPECT_EQ(t.words.size(), 22u);
  ASSERT_TRUE(t.pieces.has_value());
  EXPECT_EQ(t.pieces->vectors.rows, 44u);
  EXPECT_EQ(t.pieces->vectors.cols, 768u);
  EXPECT_EQ(t.pieces->token_ids[43], 2043);
  EXPECT_EQ(t.pieces->word_index[43], 21);
  EXPECT_FLOAT_EQ(t.pieces->vectors.at(1, 0), static_cast<float>(768 % 997) / 997.0f);
}

TEST(RawTextNode, AbsentTextIsNotAnError) {
  TempDir tmp;
  RawVideoJob none;
  none.video_path = (tmp / "v.mp4").string();
  const RawText a = RawTextNode{}(none);
  EXPECT_TRUE(a.status.absent()) << a.status.reason();
  EXPECT_NE(a.status.message.find("no word timings"), std::string::npos);
  const RawText b = RawTextNode{}(librivox_job(tmp, 0));
  EXPECT_TRUE(b.status.absent()) << b.status.reason();
  EXPECT_EQ(b.words.size(), 22u);
  EXPECT_NE(b.status.message.find("no word pieces"), std::string::npos);
  EXPECT_FALSE(b.pieces.has_value());
}

TEST(RawTextNode, PiecesThatDoNotFitOrAreIncompleteAreErrors) {
  TempDir tmp;
  RawVideoJob j = librivox_job(tmp, 46);  // pieces 44, 45 point at word 22: there are 22 words
  RawText t = RawTextNode{}(j);
  EXPECT_EQ(t.status.kind, OutcomeStatus::Kind::kInvalid);
  EXPECT_EQ(t.status.node, RawTextNode::kName);
  EXPECT_NE(t.status.reason().find("the word timings have 22 words"), std::string::npos) << t.status.reason();
  EXPECT_NE(t.status.reason().find(j.word_pieces_path), std::string::npos) << t.status.reason();

  j = librivox_job(tmp, 44);
  write_npy_int64(j.tokens_path, {1, 2, 3});
  t = RawTextNode{}(j);
  EXPECT_NE(t.status.reason().find("token ids have 3 entries but the vectors have 44 rows"), std::string::npos) << t.status.reason();

  j = librivox_job(tmp, 44);
  {
    std::vector<float> v(44 * 768, 0.5f);
    v[3 * 768 + 7] = std::nanf("");
    write_npy_f32(j.bert_path, 44, 768, v);
  }
  EXPECT_EQ(RawTextNode{}(j).status.reason(),
            "raw_text: " + j.bert_path + ": the array has 1 NaN or infinite value (first at row 3, column 7)");

  j = librivox_job(tmp, 44);
  write_npy_f32(j.bert_path, 2, 3, {1, 2, 3, 4, 5, 6});
  EXPECT_NE(RawTextNode{}(j).status.reason().find("expected P x 768"), std::string::npos);

  j = librivox_job(tmp, 44);
  j.tokens_path.clear();
  EXPECT_NE(RawTextNode{}(j).status.reason().find("reader.tokens.npy"), std::string::npos);

  j = librivox_job(tmp, 44);
  j.word_timings_path.clear();
  EXPECT_NE(RawTextNode{}(j).status.reason().find("no word timings to align"), std::string::npos);

  j = librivox_job(tmp, 0);
  write_text_file(j.word_timings_path, "{\"w\": [");
  EXPECT_NE(RawTextNode{}(j).status.reason().find(j.word_timings_path), std::string::npos);

  // Files that fit in shape but give text to few or no frames: no pieces at all, pieces of the
  // first word only, words without a word (only silence).
  j = librivox_job(tmp, 44);
  write_npy_f32(j.bert_path, 0, 768, {});
  write_npy_int64(j.tokens_path, {});
  write_text_file(j.word_pieces_path, "piece,word_index\n");
  EXPECT_NE(RawTextNode{}(j).status.reason().find("it lists no word piece for the 22 timed words"), std::string::npos)
      << RawTextNode{}(j).status.reason();
  j = librivox_job(tmp, 44);
  std::string first_word = "piece,word_index\n";
  for (int p = 0; p < 44; ++p) first_word += "p,0\n";
  write_text_file(j.word_pieces_path, first_word);
  EXPECT_NE(RawTextNode{}(j).status.reason().find("the word pieces end at word 0 but the word timings have 22 words"), std::string::npos)
      << RawTextNode{}(j).status.reason();
  j = librivox_job(tmp, 44);
  write_text_file(j.word_timings_path, "{\"w\": [{\"t\": \"<sil>\", \"b\": 0, \"d\": 1}]}");
  EXPECT_NE(RawTextNode{}(j).status.reason().find(j.word_timings_path + ": holds no word"), std::string::npos)
      << RawTextNode{}(j).status.reason();
}

}  // namespace
}  // namespace zsm
