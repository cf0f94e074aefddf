#include "storage/style_bank_rows_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

Array2D<float> three_rows() {
  Array2D<float> m(3, 2);
  m.values = {1, 0, 0, 1, 0.6f, 0.8f};
  return m;
}

std::string why(const std::string& path, const std::string& stamp, std::size_t cols) {
  std::string reason;
  EXPECT_FALSE(MappedStyleBankRows::open(path, stamp, cols, &reason).has_value());
  return reason;
}

TEST(StyleBankRowsFile, MapsBackTheRowsAndIdsItWrote) {
  testing::TempDir dir;
  const auto path = style_bank_rows_file_path((dir / "bank.db").string());
  EXPECT_EQ(path, (dir / "bank.db.matrix").string());
  write_style_bank_rows_file(path, "id/3/3/9", three_rows(), {4, 7, 9});
  const auto m = MappedStyleBankRows::open(path, "id/3/3/9", 2);
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->rows(), 3u);
  ASSERT_EQ(m->cols(), 2u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(m->unit_rows()[i], three_rows().values[i]);
  EXPECT_EQ(m->vector_ids()[0], 4);
  EXPECT_EQ(m->vector_ids()[2], 9);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(m->unit_rows()) % 64, 0u);  // rows aligned for the scan
  // No temporary file is left behind.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(StyleBankRowsFile, RefusesAnotherStampWidthOrAMissingFile) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db.matrix").string();
  EXPECT_EQ(why(path, "id/1/3/3", 2), "missing");
  write_style_bank_rows_file(path, "id/1/3/3", three_rows(), {1, 2, 3});
  EXPECT_EQ(why(path, "id/2/3/3", 2), "made from another state of the bank");
  EXPECT_EQ(why(path, "id/1/3/33", 2), "made from another state of the bank");
  EXPECT_EQ(why(path, "id/1/3/3", 3), "of another vector width");
  // An empty bank's file is a valid file of no rows.
  write_style_bank_rows_file(path, "id/4/0/0", Array2D<float>(0, 2), {});
  const auto empty = MappedStyleBankRows::open(path, "id/4/0/0", 2);
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->rows(), 0u);
}

TEST(StyleBankRowsFile, RefusesATruncatedOrDamagedFile) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db.matrix").string();
  write_style_bank_rows_file(path, "id/1/3/3", three_rows(), {1, 2, 3});
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 4);  // a write cut short
  EXPECT_EQ(why(path, "id/1/3/3", 2), "truncated");
  std::filesystem::resize_file(path, 10);
  EXPECT_EQ(why(path, "id/1/3/3", 2), "truncated header");

  write_style_bank_rows_file(path, "id/1/3/3", three_rows(), {1, 2, 3});
  {  // a row count that disagrees with the file's layout
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    const std::uint64_t rows = 1000;
    f.write(reinterpret_cast<const char*>(&rows), sizeof rows);
  }
  EXPECT_EQ(why(path, "id/1/3/3", 2), "damaged header");
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << std::string(200, 'x');
  }
  EXPECT_EQ(why(path, "id/1/3/3", 2), "not a rows file");
}

TEST(StyleBankRowsFile, AFailedWriteNamesTheFileAndKeepsThePreviousOne) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db.matrix").string();
  write_style_bank_rows_file(path, "id/1/3/3", three_rows(), {1, 2, 3});
  try {
    write_style_bank_rows_file(path, "id/2/3/3", three_rows(), {1, 2});  // ids do not match the rows
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  const auto missing_dir = (dir / "no" / "bank.db.matrix").string();
  try {
    write_style_bank_rows_file(missing_dir, "id/2/3/3", three_rows(), {1, 2, 3});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(MappedStyleBankRows::open(path, "id/1/3/3", 2).has_value());
}

}  // namespace
}  // namespace zsm
