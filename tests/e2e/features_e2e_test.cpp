// `zsm-pipeline features` end to end: the real binary on real fixtures, the .npy it writes read
// back byte by byte as the NumPy format defines it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

struct Npy {
  std::string dict;
  std::vector<float> data;
};

Npy read_npy_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  Npy n;
  EXPECT_GE(bytes.size(), 10u);
  if (bytes.size() < 10) return n;
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const std::size_t len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  n.dict = bytes.substr(10, len);
  const std::size_t data_bytes = bytes.size() - 10 - len;
  n.data.resize(data_bytes / 4);
  std::memcpy(n.data.data(), bytes.data() + 10 + len, n.data.size() * 4);
  return n;
}

std::string quoted(const fs::path& p) {
  std::string out = "'";  // appends: GCC 12 -Wrestrict false positive on "lit" + string
  out.append(p.string()).append("'");
  return out;
}

TEST(FeaturesCommand, FbankOfKaldiTestWav) {
  testing::TempDir dir("zsm_e2e");
  const fs::path wav = fs::path(testing::fixtures_dir()) / "kaldi" / "test.wav";
  const fs::path out = dir / "fbank.npy";
  std::string log;
  const int rc = testing::run_command(testing::binary_path() + " features " + quoted(wav) +
                                          " --kind fbank --out " + quoted(out), &log, true);
  ASSERT_EQ(rc, 0) << log;
  const Npy n = read_npy_bytes(out);
  // test.wav: 23023 samples at 16 kHz -> 1 + (23023 - 400) / 160 = 142 frames (as HTK's 142) x 128.
  EXPECT_NE(n.dict.find("'descr': '<f4'"), std::string::npos) << n.dict;
  EXPECT_NE(n.dict.find("'fortran_order': False"), std::string::npos) << n.dict;
  EXPECT_NE(n.dict.find("'shape': (142, 128)"), std::string::npos) << n.dict;
  ASSERT_EQ(n.data.size(), 142u * 128u);
  for (float v : n.data) ASSERT_TRUE(std::isfinite(v));
}

TEST(FeaturesCommand, PatsFeaturesOfAVideo) {
  testing::TempDir dir("zsm_e2e");
  const fs::path mpg = fs::path(testing::fixtures_dir()) / "video" / "grid-bbaf2n.mpg";
  std::string log;
  ASSERT_EQ(testing::run_command(testing::binary_path() + " features " + quoted(mpg) + " --kind log_mel_512 --out " +
                                     quoted(dir / "a.npy"), &log, true), 0) << log;
  const Npy a = read_npy_bytes(dir / "a.npy");
  EXPECT_NE(a.dict.find(", 128)"), std::string::npos) << a.dict;
  ASSERT_EQ(testing::run_command(testing::binary_path() + " -q features " + quoted(mpg) + " --out " +
                                     quoted(dir / "b.npy"), &log, true), 0) << log;
  const Npy b = read_npy_bytes(dir / "b.npy");  // default kind: log_mel_400
  EXPECT_NE(b.dict.find(", 64)"), std::string::npos) << b.dict;
  EXPECT_GT(b.data.size(), 64u * 250u) << "about 100 frames per second of a 3 s clip";
}

TEST(FeaturesCommand, ErrorsNameTheFileAndFail) {
  testing::TempDir dir("zsm_e2e");
  const fs::path mp4 = fs::path(testing::fixtures_dir()) / "video" / "signer-720p-9f.mp4";
  std::string log;
  EXPECT_EQ(testing::run_command(testing::binary_path() + " features " + quoted(mp4) + " --out " +
                                     quoted(dir / "x.npy"), &log, true), 1);
  EXPECT_NE(log.find(mp4.string()), std::string::npos) << log;
  EXPECT_NE(log.find("has no audio stream"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "x.npy"));
  log.clear();
  EXPECT_EQ(testing::run_command(testing::binary_path() + " features " + quoted(mp4) + " --kind mfcc --out " +
                                     quoted(dir / "x.npy"), &log, true), 2) << log;
}

}  // namespace
}  // namespace zsm
