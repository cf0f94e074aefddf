#include "storage/missing_intervals.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(MissingIntervals, ReadsVariableLengthStrings) {
  testing::TempDir dir;
  testing::write_missing_intervals(dir.str(), {"120145", "cmu0000025735"});
  const auto ids = read_missing_intervals((dir / "missing_intervals.h5").string());
  EXPECT_EQ(ids, (std::unordered_set<std::string>{"120145", "cmu0000025735"}));
}

TEST(MissingIntervals, ReadsFixedLengthStrings) {
  testing::TempDir dir;
  const auto path = (dir / "missing_intervals.h5").string();
  {
    H5::H5File file(path, H5F_ACC_TRUNC);
    H5::StrType type(H5::PredType::C_S1, 8);
    const hsize_t dims[1] = {2};
    H5::DataSet ds = file.createDataSet("intervals", type, H5::DataSpace(1, dims));
    const char data[16] = {'1', '2', '3', 0, 0, 0, 0, 0, 'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'};
    ds.write(data, type);
  }
  EXPECT_EQ(read_missing_intervals(path), (std::unordered_set<std::string>{"123", "abcdefgh"}));
}

TEST(MissingIntervals, RejectsNonHdf5AndWrongLayout) {
  testing::TempDir dir;
  const auto text = (dir / "missing_intervals.h5").string();
  std::ofstream(text) << "hello";
  EXPECT_THROW(read_missing_intervals(text), InputError);
  const auto wrong = (dir / "wrong.h5").string();
  {
    H5::H5File file(wrong, H5F_ACC_TRUNC);
    const hsize_t dims[1] = {3};
    file.createDataSet("other", H5::PredType::NATIVE_INT, H5::DataSpace(1, dims));
  }
  try {
    read_missing_intervals(wrong);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no dataset 'intervals'"), std::string::npos);
  }
}

}  // namespace
}  // namespace zsm
