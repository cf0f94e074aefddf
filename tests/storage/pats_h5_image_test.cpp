// read_pats_interval_image (added for ingest) against read_pats_interval on the same file.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PatsH5Image, ReadsTheSameAsFromTheFile) {
  testing::TempDir dir;
  const auto path = (dir / "1.h5").string();
  auto written = testing::make_pats_interval(90, 3);
  written.text_bert.reset();
  write_pats_interval(path, written);
  const auto bytes = file_bytes(path);
  std::vector<std::string> missing_file, missing_image;
  const auto from_file = read_pats_interval(path, {}, &missing_file);
  const auto from_image = read_pats_interval_image(path, bytes.data(), bytes.size(), {}, &missing_image);
  EXPECT_EQ(missing_image, missing_file);
  EXPECT_NE(std::find(missing_image.begin(), missing_image.end(), "text/bert"), missing_image.end());
  ASSERT_TRUE(from_image.pose_normalize && from_image.log_mel_512 && from_image.text_tokens);
  EXPECT_EQ(from_image.pose_normalize->values, written.pose_normalize->values);
  EXPECT_EQ(from_image.log_mel_512->values, from_file.log_mel_512->values);
  EXPECT_EQ(*from_image.text_tokens, *written.text_tokens);
  EXPECT_EQ(from_image.attributes, from_file.attributes);
  // The same bytes opened twice at once (HDF5 must not mistake them for one open file).
  const auto again = read_pats_interval_image(path, bytes.data(), bytes.size());
  EXPECT_EQ(again.frames(), 90u);
}

TEST(PatsH5Image, TruncatedOrForeignBytesAreInputErrors) {
  testing::TempDir dir;
  const auto path = (dir / "1.h5").string();
  write_pats_interval(path, testing::make_pats_interval(90, 4));
  const auto bytes = file_bytes(path);
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), bytes.size() / 2), InputError);
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), 100), InputError);
  const std::string text = "this is a text file, not HDF5";
  try {
    read_pats_interval_image(path, text.data(), text.size());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), 0), InputError);
}

}  // namespace
}  // namespace zsm
