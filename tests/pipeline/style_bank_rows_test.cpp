// The style bank's unit rows for segment scans (pipeline/style_bank_rows.h): mapped from the rows
// file only while it matches the bank, otherwise read from the bank and the file rewritten; a
// query over segments answers the same either way.
#include "pipeline/style_bank_rows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/error.h"
#include "eval/cosine_top_k.h"
#include "pipeline/style_queries.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

const StyleBankModel kModel{"0123456789abcdef0123456789abcdef", "text,speech,pose", 4};

StyleBankSpeakerRecord speaker(const std::string& name, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  StyleBankSpeakerRecord r{name, "seen", "catalog", n, {}};
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<float> v(kModel.style_dim);
    for (auto& x : v) x = g(rng);
    r.vectors.push_back({"iv_" + name, "train", 64 * i, v});
  }
  return r;
}

// The rows as the bank holds them, normalised: what both paths must give.
void expect_rows_of_bank(const StyleBankRows& rows, const StyleBank& bank) {
  StyleBankMatrix m = bank.matrix();
  normalize_rows(m.values);
  ASSERT_EQ(rows.rows(), m.values.rows);
  ASSERT_EQ(rows.cols(), m.values.cols);
  for (std::size_t r = 0; r < m.values.rows; ++r) {
    EXPECT_EQ(rows.vector_id(r), m.vector_ids[r]);
    for (std::size_t c = 0; c < m.values.cols; ++c) ASSERT_EQ(rows.unit_rows()[r * m.values.cols + c], m.values.at(r, c));
  }
}

TEST(StyleBankRows, MapsTheRowsFileOnlyWhileItMatchesTheBank) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  const auto rows_file = style_bank_rows_file_path(path);
  StyleBank bank = StyleBank::open(path);
  bank.put_speakers(kModel, {speaker("a", 5, 1), speaker("b", 7, 2)});
  {
    const auto rows = StyleBankRows::load(bank, /*rewrite_stale=*/false);
    EXPECT_FALSE(rows.mapped());
    expect_rows_of_bank(rows, bank);
    EXPECT_FALSE(fs::exists(rows_file));
  }
  {
    const auto rows = StyleBankRows::load(bank);  // reads the bank and writes the file
    EXPECT_FALSE(rows.mapped());
    EXPECT_TRUE(fs::exists(rows_file));
  }
  {
    const auto rows = StyleBankRows::load(bank);
    EXPECT_TRUE(rows.mapped());
    expect_rows_of_bank(rows, bank);
  }
  bank.put_speakers(kModel, {speaker("c", 3, 3)});  // the file is now stale
  {
    const auto rows = StyleBankRows::load(bank, false);
    EXPECT_FALSE(rows.mapped());
    expect_rows_of_bank(rows, bank);
    EXPECT_EQ(rows.rows(), 15u);
  }
  EXPECT_TRUE(StyleBankRows::refresh(bank));  // what the writers do last
  EXPECT_TRUE(StyleBankRows::load(bank).mapped());
  bank.remove_speaker("a");
  {
    const auto rows = StyleBankRows::load(bank);
    EXPECT_FALSE(rows.mapped());
    expect_rows_of_bank(rows, bank);
    EXPECT_EQ(rows.rows(), 10u);
  }
  // A read-only opening maps the same file.
  const StyleBank reader = StyleBank::open_read_only(path);
  const auto rows = StyleBankRows::load(reader);
  EXPECT_TRUE(rows.mapped());
  expect_rows_of_bank(rows, reader);
}

TEST(StyleBankRows, ASegmentQueryAnswersTheSameFromTheFileAndFromTheBank) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank bank = StyleBank::open(path);
  bank.put_speakers(kModel, {speaker("a", 40, 4), speaker("b", 40, 5), speaker("c", 40, 6)});
  StyleQuery q;
  q.speaker = "b";
  q.k = 12;
  q.over_segments = true;
  fs::remove(style_bank_rows_file_path(path));
  const StyleQueryResult from_bank = query_style_bank(bank, q);
  ASSERT_TRUE(StyleBankRows::load(bank).mapped());  // the query wrote the file
  const StyleQueryResult from_file = query_style_bank(bank, q);
  ASSERT_EQ(from_bank.matches.size(), 12u);
  ASSERT_EQ(from_file.matches.size(), from_bank.matches.size());
  for (std::size_t i = 0; i < from_bank.matches.size(); ++i) {
    EXPECT_EQ(from_file.matches[i].vector_id, from_bank.matches[i].vector_id);
    EXPECT_EQ(from_file.matches[i].score, from_bank.matches[i].score);
    EXPECT_EQ(from_file.matches[i].interval_id, from_bank.matches[i].interval_id);
  }
}

TEST(StyleBankRows, AFileThatCannotBeWrittenOnlySlowsTheScan) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank bank = StyleBank::open(path);
  bank.put_speakers(kModel, {speaker("a", 6, 7)});
  fs::create_directory(style_bank_rows_file_path(path));  // something in the way of the rename
  EXPECT_FALSE(StyleBankRows::refresh(bank));
  const auto rows = StyleBankRows::load(bank);
  EXPECT_FALSE(rows.mapped());
  expect_rows_of_bank(rows, bank);
  std::size_t leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().string().find(".tmp.") != std::string::npos) ++leftovers;
  EXPECT_EQ(leftovers, 0u);
}

// A query vector with a NaN or an infinity has no cosine to anything: refused with the value's
// place (it gave null scores and exit 0), like an all-zero one.
TEST(StyleQueries, AVectorThatIsNotFiniteIsRefused) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  bank.put_speakers(kModel, {speaker("a", 3, 1), speaker("b", 3, 2)});
  StyleQuery q;
  q.vector_source = "q.npy";
  for (float bad : {std::nanf(""), INFINITY}) {
    q.vector = {1.f, 2.f, bad, 4.f};
    for (bool segments : {false, true}) {
      q.over_segments = segments;
      try {
        query_style_bank(bank, q);
        ADD_FAILURE() << "queried with " << bad;
      } catch (const InputError& e) {
        EXPECT_EQ(e.path(), "q.npy");
        EXPECT_EQ(e.problem(), "value 2 is not a number (NaN or infinity)");
      }
    }
  }
  q.vector = {1.f, 2.f, 3.f, 4.f};
  q.over_segments = false;
  EXPECT_EQ(query_style_bank(bank, q).matches.size(), 2u);  // the two speakers
}

// A vector of values near 1e-42 (its inverse norm past float's range) has a direction all the same: it ranks
// as the same vector at a usual size does, with finite scores, over speakers and over segments.
TEST(StyleQueries, AVectorOfTinyValuesRanksAsItsDirectionDoes) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  bank.put_speakers(kModel, {speaker("a", 3, 1), speaker("b", 3, 2)});
  for (bool segments : {false, true}) {
    StyleQuery usual, tiny;
    usual.vector = {1.f, -2.f, 3.f, 0.5f};
    for (float x : usual.vector) tiny.vector.push_back(x * 1e-42f);
    usual.over_segments = tiny.over_segments = segments;
    const auto a = query_style_bank(bank, usual).matches, b = query_style_bank(bank, tiny).matches;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].speaker, b[i].speaker);
      EXPECT_EQ(a[i].vector_id, b[i].vector_id);
      EXPECT_TRUE(std::isfinite(b[i].score));
      EXPECT_NEAR(a[i].score, b[i].score, 1e-3);  // 1e-42 keeps about three digits in float
    }
  }
}

// --segment's forms (what `style query` checks before opening the bank, so that a malformed one is
// a usage error): a vector id bare or as #id, or INTERVAL_ID:FIRST_FRAME whose interval may hold
// colons itself.
TEST(StyleQueries, ASegmentReferenceIsAVectorIdOrAnIntervalAndFrame) {
  EXPECT_EQ(parse_segment_reference("42").vector_id, "42");
  EXPECT_EQ(parse_segment_reference("#42").vector_id, "42");
  const auto seg = parse_segment_reference("speaker:take:2:128");
  EXPECT_TRUE(seg.problem.empty());
  EXPECT_TRUE(seg.vector_id.empty());
  EXPECT_EQ(seg.interval_id, "speaker:take:2");
  EXPECT_EQ(seg.first_frame, "128");
  for (const std::string bad : {"abc", "", "#", ":12", "a:", "a:1x", "#a1"}) {
    const auto ref = parse_segment_reference(bad);
    EXPECT_EQ(ref.problem, "expected INTERVAL_ID:FIRST_FRAME or a vector id (42 or #42), got \"" + bad + "\"") << bad;
    EXPECT_TRUE(ref.vector_id.empty() && ref.interval_id.empty() && ref.first_frame.empty()) << bad;
  }
}

}  // namespace
}  // namespace zsm
