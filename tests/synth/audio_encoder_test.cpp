// media/audio_encoder: files decoded back with media/audio_decoder (libavformat) and compared
// with what went in.
#include "media/audio_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<float> tone(int rate, double seconds, double hz) {
  std::vector<float> s(static_cast<std::size_t>(rate * seconds));
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = 0.5f * static_cast<float>(std::sin(2 * std::numbers::pi * hz * static_cast<double>(i) / rate));
  return s;
}

// Best normalised correlation of b against a over small lags (codecs add a delay).
double best_correlation(const std::vector<float>& a, const std::vector<float>& b, int max_lag) {
  double best = -1;
  for (int lag = 0; lag <= max_lag; ++lag) {
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i + static_cast<std::size_t>(lag) < b.size() && i < a.size(); ++i) {
      const double x = a[i], y = b[i + static_cast<std::size_t>(lag)];
      ab += x * y, aa += x * x, bb += y * y;
    }
    if (aa > 0 && bb > 0) best = std::max(best, ab / std::sqrt(aa * bb));
  }
  return best;
}

TEST(AudioEncoder, Mp3RoundTripKeepsDurationAndSignal) {
  zsm::testing::TempDir dir;
  const auto in = tone(22050, 1.5, 440);
  const std::string path = (dir / "tone.mp3").string();
  write_audio_file(path, in, 22050);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const DecodedAudio out = decode_audio(path);
  EXPECT_EQ(out.sample_rate, 22050);
  EXPECT_NEAR(out.duration_seconds(), 1.5, 0.1);
  EXPECT_GT(best_correlation(in, out.samples, 3000), 0.9);
}

TEST(AudioEncoder, WavIsLossless16Bit) {
  zsm::testing::TempDir dir;
  const auto in = tone(16000, 0.5, 300);
  const std::string path = (dir / "tone.wav").string();
  write_audio_file(path, in, 16000);
  const DecodedAudio out = decode_audio(path);
  ASSERT_EQ(out.samples.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) ASSERT_NEAR(out.samples[i], in[i], 1.0 / 32767 + 1e-6);
}

TEST(AudioEncoder, AacInM4a) {
  zsm::testing::TempDir dir;
  const auto in = tone(22050, 1.0, 500);
  const std::string path = (dir / "tone.m4a").string();
  write_audio_file(path, in, 22050, 96000);
  const DecodedAudio out = decode_audio(path);
  EXPECT_NEAR(out.duration_seconds(), 1.0, 0.1);
  EXPECT_GT(best_correlation(in, out.samples, 3000), 0.9);
}

TEST(AudioEncoder, SameInputSameBytes) {
  zsm::testing::TempDir dir;
  const auto in = tone(22050, 0.7, 200);
  write_audio_file((dir / "a.mp3").string(), in, 22050);
  write_audio_file((dir / "b.mp3").string(), in, 22050);
  EXPECT_EQ(std::filesystem::file_size(dir / "a.mp3"), std::filesystem::file_size(dir / "b.mp3"));
  std::string out;
  EXPECT_EQ(zsm::testing::run_command("cmp " + (dir / "a.mp3").string() + " " + (dir / "b.mp3").string(), &out), 0);
}

TEST(AudioEncoder, UnknownExtensionOrFolderIsAnError) {
  zsm::testing::TempDir dir;
  EXPECT_THROW(write_audio_file((dir / "x.ogg").string(), tone(8000, 0.1, 100), 8000), Error);
  EXPECT_THROW(write_audio_file((dir / "missing" / "x.mp3").string(), tone(8000, 0.1, 100), 8000), Error);
}

}  // namespace
}  // namespace zsm
