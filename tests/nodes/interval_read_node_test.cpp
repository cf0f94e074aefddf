#include "nodes/interval_read_node.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

PatsWorkItem item_for(const std::string& path, std::size_t frames) {
  return {"7", "oliver", "train", path, 2.0, 2.0 + static_cast<double>(frames) / 15.0};
}

TEST(IntervalReadNode, CataloguesAGoodFileWithItsModalitiesAndIdentity) {
  testing::TempDir dir;
  const auto path = (dir / "7.h5").string();
  auto iv = testing::make_pats_interval(100, 1);
  iv.text_bert.reset();
  write_pats_interval(path, iv);
  const IntervalReadNode node(nullptr, 10);
  const auto out = node(item_for(path, 100));
  ASSERT_EQ(out.kind, IntervalOutcome::Kind::kCatalogued) << out.failure.reason;
  EXPECT_EQ(out.interval.frames, 100u);
  EXPECT_TRUE(out.interval.has_pose && out.interval.has_log_mel_400 && out.interval.has_log_mel_512);
  EXPECT_FALSE(out.interval.has_bert);
  EXPECT_TRUE(out.interval.has_tokens);
  EXPECT_EQ(out.interval.size_bytes, fs::file_size(path));
  EXPECT_EQ(out.interval.content_hash.size(), 32u);
  EXPECT_NE(std::find(out.notes.begin(), out.notes.end(), "missing key text/bert"), out.notes.end());
  EXPECT_NE(out.interval.notes.find("text/bert"), std::string::npos);
}

// Which changes make a stamp stale is storage/file_stamp's (tests/storage/file_stamp_test.cpp).
TEST(IntervalReadNode, SkipsAFileTheCatalogAlreadyHasUnlessTheHopChanged) {
  testing::TempDir dir;
  const auto path = (dir / "7.h5").string();
  write_pats_interval(path, testing::make_pats_interval(100, 2));
  const auto first = IntervalReadNode(nullptr, 10)(item_for(path, 100));
  ASSERT_EQ(first.kind, IntervalOutcome::Kind::kCatalogued);
  const auto& i = first.interval;
  std::unordered_map<std::string, CatalogFileStamp> stamps{
      {"7", {i.speaker, i.split, i.path, i.start_time, i.end_time, i.size_bytes, i.mtime_ns, i.content_hash, 10,
             "missing key text/bert; missing key text/w2v"}}};
  const auto unchanged = IntervalReadNode(&stamps, 10)(item_for(path, 100));
  EXPECT_EQ(unchanged.kind, IntervalOutcome::Kind::kUnchanged);
  EXPECT_EQ(unchanged.notes, (std::vector<std::string>{"missing key text/bert", "missing key text/w2v"}));
  EXPECT_EQ(IntervalReadNode(&stamps, 20)(item_for(path, 100)).kind, IntervalOutcome::Kind::kCatalogued);
}

TEST(IntervalReadNode, EveryBadFileBecomesAFailureWithAReason) {
  testing::TempDir dir;
  const IntervalReadNode node(nullptr, 10);
  const auto reason_for = [&](const std::string& path) {
    const auto out = node(item_for(path, 100));
    EXPECT_EQ(out.kind, IntervalOutcome::Kind::kFailed) << path;
    EXPECT_EQ(out.failure.path, path);
    EXPECT_EQ(out.failure.interval_id, "7");
    return out.failure.reason;
  };
  const auto good = (dir / "good.h5").string();
  write_pats_interval(good, testing::make_pats_interval(100, 3));

  const auto truncated = (dir / "truncated.h5").string();
  fs::copy_file(good, truncated);
  fs::resize_file(truncated, fs::file_size(good) / 3);
  EXPECT_NE(reason_for(truncated).find("truncated"), std::string::npos);

  const auto text = (dir / "text.h5").string();
  std::ofstream(text) << "interval_id,speaker\n";
  EXPECT_NE(reason_for(text).find("not an HDF5 file"), std::string::npos);

  const auto no_normalize = (dir / "no_normalize.h5").string();
  auto iv = testing::make_pats_interval(100, 4);
  iv.pose_normalize.reset();
  write_pats_interval(no_normalize, iv);
  EXPECT_EQ(reason_for(no_normalize), "missing key pose/normalize");

  const auto nan = (dir / "nan.h5").string();
  iv = testing::make_pats_interval(100, 5);
  iv.pose_data->at(0, 0) = std::numeric_limits<double>::quiet_NaN();
  write_pats_interval(nan, iv);
  EXPECT_NE(reason_for(nan).find("NaN or infinite"), std::string::npos);

  // A file that cannot be stamped (storage/file_stamp's reasons: tests/storage/file_stamp_test.cpp).
  EXPECT_NE(reason_for((dir / "absent.h5").string()).find("cannot be read"), std::string::npos);
}

// The CSV row says 100 frames and the file holds 200: catalogued from the file's frames, noted.
TEST(IntervalReadNode, ACsvDurationThatDisagreesIsANote) {
  testing::TempDir dir;
  const auto longer = (dir / "longer.h5").string();
  write_pats_interval(longer, testing::make_pats_interval(200, 6));
  const auto out = IntervalReadNode(nullptr, 10)(item_for(longer, 100));
  ASSERT_EQ(out.kind, IntervalOutcome::Kind::kCatalogued) << out.failure.reason;
  EXPECT_NE(out.interval.notes.find("the CSV row lasts"), std::string::npos) << out.interval.notes;
}

}  // namespace
}  // namespace zsm

namespace zsm {
namespace {

// An optional key that cannot be read as PATS says (here text/tokens holds strings) is left out
// with a note; the same problem in a required key fails the interval.
TEST(IntervalReadNode, AnUnreadableOptionalKeyIsLeftOutWithANote) {
  testing::TempDir dir;
  const auto write_with_text_key = [&](const std::string& name, bool drop_tokens, const char* key) {
    const auto path = (dir / name).string();
    auto iv = testing::make_pats_interval(100, 7);
    if (drop_tokens) iv.text_tokens.reset();
    if (std::string(key) == pats_key::kPoseNormalize) iv.pose_normalize.reset();
    write_pats_interval(path, iv);
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::StrType type(H5::PredType::C_S1, 8);
    const hsize_t dims[1] = {100};
    std::vector<char> text(800, 'a');
    file.createDataSet(key, type, H5::DataSpace(1, dims)).write(text.data(), type);
    return path;
  };
  const IntervalReadNode node(nullptr, 10);
  const auto tokens = write_with_text_key("tokens.h5", true, pats_key::kTextTokens);
  const auto out = node(item_for(tokens, 100));
  ASSERT_EQ(out.kind, IntervalOutcome::Kind::kCatalogued) << out.failure.reason;
  EXPECT_FALSE(out.interval.has_tokens);
  EXPECT_TRUE(out.interval.has_bert);
  ASSERT_EQ(out.notes.size(), 2u);  // w2v missing, tokens unreadable (not also "missing")
  EXPECT_EQ(out.notes[0], "missing key text/w2v");
  EXPECT_NE(out.notes[1].find("text/tokens unreadable, left out: text/tokens is not numeric"), std::string::npos)
      << out.notes[1];

  const auto normalize = write_with_text_key("normalize.h5", false, pats_key::kPoseNormalize);
  const auto bad = node(item_for(normalize, 100));
  ASSERT_EQ(bad.kind, IntervalOutcome::Kind::kFailed);
  EXPECT_NE(bad.failure.reason.find("pose/normalize is not numeric: it holds strings"), std::string::npos) << bad.failure.reason;

  // A compound of r and i is how h5py writes complex64/128: said so, not "a record array".
  for (const bool complex : {true, false}) {
    const auto path = (dir / (complex ? "complex.h5" : "record.h5")).string();
    auto iv = testing::make_pats_interval(100, 7);
    iv.pose_normalize.reset();
    write_pats_interval(path, iv);
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::CompType type(2 * sizeof(float));
    type.insertMember(complex ? "r" : "x", 0, H5::PredType::NATIVE_FLOAT);
    type.insertMember(complex ? "i" : "y", sizeof(float), H5::PredType::NATIVE_FLOAT);
    const hsize_t dims[2] = {100, 104};
    const std::vector<float> values(2 * 100 * 104, 1.0f);
    file.createDataSet(pats_key::kPoseNormalize, type, H5::DataSpace(2, dims)).write(values.data(), type);
    file.close();
    const auto out_c = node(item_for(path, 100));
    ASSERT_EQ(out_c.kind, IntervalOutcome::Kind::kFailed);
    EXPECT_NE(out_c.failure.reason.find(complex ? "pose/normalize is not numeric: it holds complex numbers (a compound of r and i"
                                                : "pose/normalize is not numeric: it holds a compound type (a record array)"),
              std::string::npos)
        << out_c.failure.reason;
  }
}

}  // namespace
}  // namespace zsm
