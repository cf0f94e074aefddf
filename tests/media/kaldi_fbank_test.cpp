// Kaldi-compatible fbank against HTK HCopy's output for kaldi/test.wav (fbank1.conf, fbank2.conf),
// with the options and the 0.001 tolerance of Kaldi's own feature-fbank-test.cc (first and last
// 10 frames ignored).
#include "media/kaldi_fbank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "media/audio_decoder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

std::uint32_t read_be32(std::ifstream& in) {
  unsigned char b[4];
  in.read(reinterpret_cast<char*>(b), 4);
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
}

// HTK parameter file: nSamples i32, sampPeriod i32, sampSize i16, parmKind i16, big-endian floats.
Array2D<float> read_htk(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::uint32_t frames = read_be32(in);
  read_be32(in);  // sample period
  unsigned char h[4];
  in.read(reinterpret_cast<char*>(h), 4);
  const int samp_size = (h[0] << 8) | h[1];
  const std::size_t cols = static_cast<std::size_t>(samp_size) / 4;
  Array2D<float> a(frames, cols);
  for (auto& v : a.values) {
    const std::uint32_t bits = read_be32(in);
    float f;
    static_assert(sizeof f == sizeof bits);
    std::memcpy(&f, &bits, sizeof f);
    v = f;
  }
  EXPECT_TRUE(in.good()) << path;
  return a;
}

void compare_with_htk(const std::string& reference_name, double low_freq) {
  const fs::path dir = fs::path(testing::fixtures_dir()) / "kaldi";
  const DecodedAudio audio = decode_audio((dir / "test.wav").string());
  ASSERT_EQ(audio.sample_rate, 16000);
  const Array2D<float> htk = read_htk(dir / reference_name);
  const Array2D<float> ours = kaldi_fbank(audio.samples, audio.sample_rate, htk_hcopy_fbank_options(low_freq));
  ASSERT_EQ(ours.rows, htk.rows);
  ASSERT_EQ(ours.cols, htk.cols);
  ASSERT_EQ(htk.cols, 23u);
  int bad = 0;
  double worst = 0;
  for (std::size_t i = 10; i + 10 < ours.rows; ++i)
    for (std::size_t j = 0; j < ours.cols; ++j) {
      const double d = std::abs(static_cast<double>(ours.at(i, j)) - htk.at(i, j));
      worst = std::max(worst, d);
      if (d > 0.001 && ++bad <= 5)
        ADD_FAILURE() << "frame " << i << " bin " << j << ": ours " << ours.at(i, j) << ", HTK " << htk.at(i, j);
    }
  EXPECT_EQ(bad, 0) << "largest difference " << worst;
  ::testing::Test::RecordProperty("largest_difference", std::to_string(worst));
}

TEST(KaldiFbank, MatchesHtkHCopyFbank1) { compare_with_htk("test.wav.fbank_htk.1", 0.0); }
TEST(KaldiFbank, MatchesHtkHCopyFbank2) { compare_with_htk("test.wav.fbank_htk.2", 25.0); }

TEST(KaldiFbank, AudioSpectrogramTransformerShape) {
  const fs::path wav = fs::path(testing::fixtures_dir()) / "kaldi" / "test.wav";
  const DecodedAudio audio = decode_audio(wav.string());
  const Array2D<float> f = kaldi_fbank(audio.samples, audio.sample_rate, KaldiFbankOptions{});
  // snip_edges: 1 + (n - 400) / 160 frames of 128 bins.
  EXPECT_EQ(f.rows, 1 + (audio.samples.size() - 400) / 160);
  EXPECT_EQ(f.cols, 128u);
  for (float v : f.values) ASSERT_TRUE(std::isfinite(v));
}

TEST(KaldiFbank, FrameCountsFollowKaldi) {
  KaldiFbankOptions o;
  EXPECT_EQ(kaldi_frame_count(16000, 16000, o), 98);  // 1 + (16000 - 400) / 160
  EXPECT_EQ(kaldi_frame_count(399, 16000, o), 0);
  o.snip_edges = false;
  EXPECT_EQ(kaldi_frame_count(16000, 16000, o), 100);  // (n + shift / 2) / shift
}

TEST(KaldiFbank, EnergyColumnPlacement) {
  std::vector<float> y(4000);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = static_cast<float>(0.1 * std::sin(0.05 * static_cast<double>(i)));
  KaldiFbankOptions o;
  o.num_mel_bins = 23;
  o.use_energy = true;
  const auto first = kaldi_fbank(y, 16000, o);
  o.htk_compat = true;
  const auto last = kaldi_fbank(y, 16000, o);
  ASSERT_EQ(first.cols, 24u);
  EXPECT_EQ(first.at(3, 0), last.at(3, 23));
  EXPECT_EQ(first.at(3, 1), last.at(3, 0));
}

}  // namespace
}  // namespace zsm
