// STFT against librosa's reference data core-stft-005/006.mat (complex D of test1_22050.wav,
// mono mix), as librosa's own test_stft does: center=False, a Hann window of hann_w samples (or
// ones when hann_w is 0), D conjugated (the MATLAB reference used ' instead of .').
#include "media/stft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "media/audio_decoder.h"
#include "tests/media/mat_file.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

void check_stft_fixture(const std::string& name) {
  const fs::path dir = fs::path(testing::fixtures_dir()) / "librosa";
  testing::MatFile mat((dir / name).string());
  const DecodedAudio audio = decode_audio((dir / "test1_22050.wav").string());
  ASSERT_EQ(audio.sample_rate, static_cast<int>(mat.scalar("sr")));

  StftParams p;
  p.n_fft = static_cast<int>(mat.scalar("nfft"));
  p.hop_length = static_cast<int>(mat.scalar("hop_length"));
  const int hann_w = static_cast<int>(mat.scalar("hann_w"));
  p.window = hann_w == 0 ? WindowKind::kRectangular : WindowKind::kHann;
  p.win_length = hann_w == 0 ? 0 : hann_w;
  p.center = false;

  std::size_t bins = 0;
  std::size_t frames = 0;
  const auto reference = mat.complex("D", &bins, &frames);
  const Array2D<std::complex<float>> ours = stft(audio.samples, p);
  ASSERT_EQ(ours.cols, bins);
  ASSERT_EQ(ours.rows, frames);

  // Our FFT runs in float32 (librosa's in float64 before storing complex64), so rounding errors
  // scale with each frame's energy, not with a bin's own value: we require np.allclose's rtol 1e-5
  // with an atol of 1e-6 of the frame's largest magnitude, and report the worst relative error.
  double worst = 0;
  int bad = 0;
  std::size_t strict_bad = 0;
  for (std::size_t t = 0; t < frames; ++t) {
    double frame_max = 0;
    for (std::size_t k = 0; k < bins; ++k) frame_max = std::max(frame_max, std::abs(reference[k + t * bins]));
    for (std::size_t k = 0; k < bins; ++k) {
      const std::complex<double> expected = std::conj(reference[k + t * bins]);
      const std::complex<double> got(ours.at(t, k).real(), ours.at(t, k).imag());
      const double err = std::abs(got - expected);
      const double tol = 1e-6 * frame_max + 1e-5 * std::abs(expected);
      if (err > tol) ++bad;
      if (err > 1e-8 + 1e-5 * std::abs(expected)) ++strict_bad;
      if (frame_max > 0) worst = std::max(worst, err / frame_max);
    }
  }
  EXPECT_EQ(bad, 0) << "worst error relative to the frame maximum: " << worst;
  std::ostringstream w;
  w << std::scientific << worst << " (cells outside plain np.allclose: " << strict_bad << " of " << bins * frames << ")";
  ::testing::Test::RecordProperty("worst_relative_error", w.str());
}

TEST(Stft, MatchesLibrosaFixture005) { check_stft_fixture("core-stft-005.mat"); }
TEST(Stft, MatchesLibrosaFixture006) { check_stft_fixture("core-stft-006.mat"); }

TEST(Stft, FrameCountsFollowLibrosa) {
  StftParams p;
  p.n_fft = 2048;
  p.hop_length = 512;
  p.center = true;
  EXPECT_EQ(stft_frame_count(22050, p), 1u + 22050u / 512u);  // librosa: 1 + n // hop when centred
  p.center = false;
  EXPECT_EQ(stft_frame_count(22050, p), 1u + (22050u - 2048u) / 512u);
  EXPECT_EQ(stft_frame_count(2047, p), 0u);
}

// A centred frame with reflect padding sees numpy.pad(y, n_fft // 2, mode="reflect").
TEST(Stft, CentredFramesUseReflectPadding) {
  std::vector<float> y(64);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = static_cast<float>(std::sin(0.3 * static_cast<double>(i)) + 0.01 * static_cast<double>(i));
  StftParams p;
  p.n_fft = 16;
  p.hop_length = 4;
  p.window = WindowKind::kRectangular;
  p.center = true;
  const auto centred = stft(y, p);
  std::vector<float> padded;
  for (int i = 8; i >= 1; --i) padded.push_back(y[static_cast<std::size_t>(i)]);
  padded.insert(padded.end(), y.begin(), y.end());
  for (int i = 62; i >= 55; --i) padded.push_back(y[static_cast<std::size_t>(i)]);
  p.center = false;
  const auto manual = stft(padded, p);
  ASSERT_EQ(centred.rows, manual.rows);
  for (std::size_t i = 0; i < centred.values.size(); ++i) {
    EXPECT_NEAR(centred.values[i].real(), manual.values[i].real(), 1e-5);
    EXPECT_NEAR(centred.values[i].imag(), manual.values[i].imag(), 1e-5);
  }
}

// A windowed cosine at an exact bin frequency: magnitude sum(w) / 2 at that bin (DFT definition).
TEST(Stft, MagnitudeOfBinCentredToneIsHalfTheWindowSum) {
  const int n_fft = 512;
  const int bin = 32;
  std::vector<float> y(4096);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = static_cast<float>(std::cos(2.0 * 3.141592653589793 * bin * static_cast<double>(i) / n_fft));
  StftParams p;
  p.n_fft = n_fft;
  p.hop_length = 160;
  p.win_length = 400;
  p.center = false;
  const auto mag = stft_magnitude(y, p, 1.0f);
  const auto w = make_window(WindowKind::kHann, 400, true);
  double sum = 0;
  for (float v : w) sum += v;
  for (std::size_t t = 0; t < mag.rows; ++t) EXPECT_NEAR(mag.at(t, bin), sum / 2, 1e-3 * sum);
  const auto pow2 = stft_magnitude(y, p, 2.0f);
  EXPECT_NEAR(pow2.at(0, bin), mag.at(0, bin) * mag.at(0, bin), 1e-3 * sum * sum);
}

}  // namespace
}  // namespace zsm
