#include "storage/missing_intervals.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <vector>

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

// missing_intervals.h5 as h5py and older tools write it: variable or fixed length, UTF-8 (h5py's
// default, `h5py.string_dtype()`) or ASCII. HDF5 converts neither way between the two character
// sets, so the reader must take the file's.
void write_string_dataset(const std::string& path, bool variable, H5T_cset_t cset, const std::vector<std::string>& ids) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  std::size_t width = 1;
  for (const auto& id : ids) width = std::max(width, id.size());
  H5Tset_size(type, variable ? H5T_VARIABLE : width);
  H5Tset_cset(type, cset);
  if (!variable) H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hsize_t dims[1] = {ids.size()};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "intervals", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  if (variable) {
    std::vector<const char*> ptrs;
    for (const auto& id : ids) ptrs.push_back(id.c_str());
    ASSERT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), 0);
  } else {
    std::vector<char> buf(ids.size() * width, '\0');
    for (std::size_t i = 0; i < ids.size(); ++i) std::copy(ids[i].begin(), ids[i].end(), buf.begin() + static_cast<std::ptrdiff_t>(i * width));
    ASSERT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), 0);
  }
  H5Dclose(ds);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(file);
}

TEST(MissingIntervals, ReadsUtf8AndAsciiStringsVariableAndFixed) {
  const std::vector<std::string> ids = {"120145", "cmu0000025735", "7"};
  for (const bool variable : {true, false})
    for (const H5T_cset_t cset : {H5T_CSET_UTF8, H5T_CSET_ASCII}) {
      SCOPED_TRACE(std::string(variable ? "variable" : "fixed") + (cset == H5T_CSET_UTF8 ? " UTF-8" : " ASCII"));
      testing::TempDir dir;
      const auto path = (dir / "missing_intervals.h5").string();
      write_string_dataset(path, variable, cset, ids);
      EXPECT_EQ(read_missing_intervals(path), (std::unordered_set<std::string>(ids.begin(), ids.end())));
    }
}

// h5py given np.array([100002, 999999]) writes 64-bit integers; hand-edited strings may carry spaces.
TEST(MissingIntervals, ReadsIntegerIdsAndTrimsStringIds) {
  testing::TempDir dir;
  const auto numbers = (dir / "numbers.h5").string();
  {
    H5::H5File file(numbers, H5F_ACC_TRUNC);
    const hsize_t dims[1] = {2};
    const long long data[2] = {100002, 999999};
    file.createDataSet("intervals", H5::PredType::STD_I64LE, H5::DataSpace(1, dims)).write(data, H5::PredType::NATIVE_LLONG);
  }
  EXPECT_EQ(read_missing_intervals(numbers), (std::unordered_set<std::string>{"100002", "999999"}));
  const auto spaced = (dir / "spaced.h5").string();
  write_string_dataset(spaced, true, H5T_CSET_UTF8, {" 100002", "100003\n"});
  EXPECT_EQ(read_missing_intervals(spaced), (std::unordered_set<std::string>{"100002", "100003"}));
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
  const auto floats = (dir / "floats.h5").string();
  {
    H5::H5File file(floats, H5F_ACC_TRUNC);
    const hsize_t dims[1] = {1};
    file.createDataSet("intervals", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
  }
  try {
    read_missing_intervals(floats);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds neither strings nor integers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
