// .npy files laid out byte by byte as the NumPy format spec (numpy/lib/format.py) defines them.
#include "media/npy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

// A version-1.0 .npy file: magic, version, little-endian u16 header length, the dict padded with
// spaces and ended by '\n' so that the data starts at a multiple of 64, then the raw data.
template <typename T>
void write_raw_npy(const std::string& path, const std::string& descr, const std::string& shape,
                   const std::vector<T>& data, bool fortran = false) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                     ", 'shape': " + shape + ", }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(dict.size() & 0xff), static_cast<char>(dict.size() >> 8)};
  out.write(len, 2);
  out << dict;
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(T)));
}

TEST(Npy, WritesTheNumpyLayout) {
  testing::TempDir dir("zsm_npy");
  Array2D<float> a(2, 3);
  for (std::size_t i = 0; i < 6; ++i) a.values[i] = static_cast<float>(i) * 0.5f;
  const std::string path = (dir / "a.npy").string();
  write_npy_float32(path, a);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  const std::string dict = bytes.substr(10, header_len);
  EXPECT_NE(dict.find("'descr': '<f4'"), std::string::npos) << dict;
  EXPECT_NE(dict.find("'fortran_order': False"), std::string::npos) << dict;
  EXPECT_NE(dict.find("'shape': (2, 3)"), std::string::npos) << dict;
  EXPECT_EQ(dict.back(), '\n');
  ASSERT_EQ(bytes.size(), 10 + header_len + 6 * 4);
  float third;
  std::memcpy(&third, bytes.data() + 10 + header_len + 2 * 4, 4);
  EXPECT_EQ(third, 1.0f);
}

TEST(Npy, RoundTrip) {
  testing::TempDir dir("zsm_npy");
  Array2D<float> a(4, 5);
  for (std::size_t i = 0; i < a.values.size(); ++i) a.values[i] = static_cast<float>(i) - 7.25f;
  write_npy_float32((dir / "r.npy").string(), a);
  const Array2D<float> b = read_npy_float32((dir / "r.npy").string());
  EXPECT_EQ(b.rows, 4u);
  EXPECT_EQ(b.cols, 5u);
  EXPECT_EQ(b.values, a.values);
  EXPECT_FALSE(std::filesystem::exists((dir / "r.npy").string() + ".tmp")) << "no temporary left behind";
}

TEST(Npy, ReadsFloat64And1D) {
  testing::TempDir dir("zsm_npy");
  write_raw_npy<double>((dir / "d.npy").string(), "<f8", "(2, 2)", {1.5, -2.0, 3.25, 1e10});
  const auto d = read_npy_float32((dir / "d.npy").string());
  EXPECT_EQ(d.rows, 2u);
  EXPECT_EQ(d.cols, 2u);
  EXPECT_EQ(d.at(1, 0), 3.25f);
  EXPECT_EQ(d.at(1, 1), 1e10f);
  write_raw_npy<float>((dir / "v.npy").string(), "<f4", "(3,)", {1, 2, 3});
  const auto v = read_npy_float32((dir / "v.npy").string());
  EXPECT_EQ(v.rows, 3u);
  EXPECT_EQ(v.cols, 1u);
}

// A finite float64 past float32's range is refused as such (it would become an infinity, and a
// later check would call it "not a number"); NaN and infinity themselves read as they are.
TEST(Npy, AFloat64PastFloat32sRangeIsRefusedAsSuch) {
  testing::TempDir dir("zsm_npy");
  const std::string huge = (dir / "huge.npy").string();
  write_raw_npy<double>(huge, "<f8", "(3,)", {1.0, -1e299, 2.0});
  try {
    read_npy_float32(huge);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), huge);
    EXPECT_EQ(e.problem(), "value 1 (-1e+299) is outside float32's range");
  }
  write_raw_npy<double>((dir / "edge.npy").string(), "<f8", "(3,)", {3.4e38, std::nan(""), -INFINITY});
  const auto edge = read_npy_float32((dir / "edge.npy").string());
  EXPECT_EQ(edge.values[0], 3.4e38f);
  EXPECT_TRUE(std::isnan(edge.values[1]));
  EXPECT_EQ(edge.values[2], -INFINITY);
}

TEST(Npy, ReadsInt64AndInt32) {
  testing::TempDir dir("zsm_npy");
  write_raw_npy<std::int64_t>((dir / "i8.npy").string(), "<i8", "(4,)", {101, 2023, -1, 1LL << 40});
  EXPECT_EQ(read_npy_int64((dir / "i8.npy").string()), (std::vector<std::int64_t>{101, 2023, -1, 1LL << 40}));
  write_raw_npy<std::int32_t>((dir / "i4.npy").string(), "<i4", "(3,)", {7, -8, 9});
  EXPECT_EQ(read_npy_int64((dir / "i4.npy").string()), (std::vector<std::int64_t>{7, -8, 9}));
}

void expect_input_error(const std::function<void()>& f, const std::string& path, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.problem().find(fragment), std::string::npos) << e.what();
  }
}

TEST(Npy, ErrorsNameTheFile) {
  testing::TempDir dir("zsm_npy");
  const std::string i8 = (dir / "i8.npy").string();
  write_raw_npy<std::int64_t>(i8, "<i8", "(2,)", {1, 2});
  expect_input_error([&] { read_npy_float32(i8); }, i8, "float32 or float64");
  const std::string f4 = (dir / "f4.npy").string();
  write_raw_npy<float>(f4, "<f4", "(2, 2)", {1, 2, 3, 4}, true);
  expect_input_error([&] { read_npy_float32(f4); }, f4, "Fortran");
  const std::string shortf = (dir / "short.npy").string();
  write_raw_npy<float>(shortf, "<f4", "(10, 10)", {1, 2, 3});
  expect_input_error([&] { read_npy_float32(shortf); }, shortf, "truncated");
  const std::string text = (dir / "text.npy").string();
  std::ofstream(text) << "hello";
  expect_input_error([&] { read_npy_int64(text); }, text, "not a .npy file");
  const std::string big = (dir / "big.npy").string();
  write_raw_npy<float>(big, ">f4", "(1,)", {1});
  expect_input_error([&] { read_npy_float32(big); }, big, "big-endian");
}

// Found by fuzz/npy_fuzz.cpp: a version-3 header whose length field says 0x277b0076 (660 MB) in a
// 79-byte file was allocated and zero-filled before reading showed it was not there (13 s and
// 755 MB per such file under the sanitizers). The other headers below, found reading the same
// code, claimed more than the file holds or more than can be counted, and escaped as
// std::bad_alloc or std::out_of_range instead of an InputError naming the file.
TEST(Npy, AHeaderClaimingMoreThanTheFileHoldsIsAnInputErrorNotAnAllocation) {
  testing::TempDir dir("zsm_npy");
  const std::string huge_header = (dir / "huge_header.npy").string();
  std::ofstream(huge_header, std::ios::binary)
      << std::string("\x93NUMPY\x03\x00\x76\x00\x7b\x27", 12) << "descr': '<i8', 'fortran_order': False, }";
  expect_input_error([&] { read_npy_int64(huge_header); }, huge_header, "truncated (incomplete .npy header)");
  expect_input_error([&] { read_npy_float32(huge_header); }, huge_header, "truncated (incomplete .npy header)");

  const std::string huge_shape = (dir / "huge_shape.npy").string();
  write_raw_npy<float>(huge_shape, "<f4", "(1099511627776, 1048576)", {1, 2, 3});
  expect_input_error([&] { read_npy_float32(huge_shape); }, huge_shape, "truncated (.npy data shorter than its shape says)");
  const std::string huge_1d = (dir / "huge_1d.npy").string();
  write_raw_npy<std::int64_t>(huge_1d, "<i8", "(4611686018427387904,)", {1});  // 2^62 elements: 2^65 bytes
  expect_input_error([&] { read_npy_int64(huge_1d); }, huge_1d, "truncated (.npy data shorter than its shape says)");
  const std::string uncountable = (dir / "uncountable.npy").string();
  write_raw_npy<std::int64_t>(uncountable, "<i8", "(4294967296, 4294967296, 4294967296)", {1});
  expect_input_error([&] { read_npy_int64(uncountable); }, uncountable, "more elements than can be counted");
  const std::string digits = (dir / "digits.npy").string();
  write_raw_npy<std::int64_t>(digits, "<i8", "(1234567890123456789012345,)", {1});
  expect_input_error([&] { read_npy_int64(digits); }, digits, "bad shape");
  const std::string no_tuple = (dir / "no_tuple.npy").string();
  write_raw_npy<std::int64_t>(no_tuple, "<i8", "", {1});
  expect_input_error([&] { read_npy_int64(no_tuple); }, no_tuple, "bad shape");
  const std::string cut = (dir / "cut.npy").string();
  std::ofstream(cut, std::ios::binary) << std::string("\x93NUMPY\x01", 7);
  expect_input_error([&] { read_npy_int64(cut); }, cut, "truncated");
}

}  // namespace
}  // namespace zsm
