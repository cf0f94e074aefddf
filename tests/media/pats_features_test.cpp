// The PATS features as docs/pats-format.md defines them. Their building blocks (STFT, mel banks)
// are checked against librosa's references in stft_test / mel_filterbank_test; here: the frame
// counts and band counts of the definition, the zero floors, resampling, and the analytic level of
// a pure tone (a bin-centred cosine of amplitude A gives |X| = A sum(w) / 2 in its bin).
#include "media/pats_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>

#include "media/audio_decoder.h"
#include "media/mel_filterbank.h"
#include "media/window.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<float> cosine(double freq, int rate, std::size_t n, double amplitude) {
  std::vector<float> y(n);
  for (std::size_t i = 0; i < n; ++i)
    y[i] = static_cast<float>(amplitude * std::cos(2 * std::numbers::pi * freq * static_cast<double>(i) / rate));
  return y;
}

TEST(LogMel400, ShapeFollowsTheDefinition) {
  const auto wav = std::filesystem::path(testing::fixtures_dir()) / "audio" / "jfk.wav";
  const DecodedAudio a = decode_audio(wav.string());
  ASSERT_EQ(a.sample_rate, 16000);
  const auto f = compute_log_mel_400(a.samples, a.sample_rate);
  EXPECT_EQ(f.cols, 64u);
  EXPECT_EQ(f.rows, 1 + (a.samples.size() - 512) / 160);  // center=False
  for (float v : f.values) ASSERT_TRUE(std::isfinite(v));
  EXPECT_TRUE(compute_log_mel_400(std::vector<float>(511, 0.1f), 16000).empty());
}

TEST(LogMel400, SilenceIsTheFloor) {
  const auto f = compute_log_mel_400(std::vector<float>(16000, 0.0f), 16000);
  ASSERT_FALSE(f.empty());
  for (float v : f.values) ASSERT_FLOAT_EQ(v, std::log(1e-6f));
}

TEST(LogMel400, ToneLevelIsAnalytic) {
  // 2000 Hz = bin 64 of a 512-point FFT at 16 kHz. The 400-sample Hann window sits in the 512 frame,
  // so the tone's magnitude at bin k is |A / 2 * W(2 pi (k - 64) / 512)| plus the mirror image at
  // -64, W being the window's DTFT, summed directly here in double (independent of FFTW).
  const double amplitude = 0.25;
  const auto f = compute_log_mel_400(cosine(2000.0, 16000, 16000, amplitude), 16000);
  MelFilterbankParams p;
  p.sample_rate = 16000;
  p.n_fft = 512;
  p.n_mels = 64;
  p.fmin = 125;
  p.fmax = 7500;
  p.norm = MelNorm::kNone;
  const auto bank = mel_filterbank(p);
  const auto w = pad_window_center(make_window(WindowKind::kHann, 400, true), 512);
  // Frame 10 starts at sample 1600, where the cosine's phase is 2 pi 2000 1600 / 16000 = 0 mod 2 pi.
  std::vector<double> magnitude(257);
  for (std::size_t k = 0; k < 257; ++k) {
    std::complex<double> x = 0;
    for (std::size_t n = 0; n < 512; ++n) {
      const double t = static_cast<double>(n);
      x += static_cast<double>(w[n]) * amplitude * std::cos(2 * std::numbers::pi * 64 * t / 512) *
           std::exp(std::complex<double>(0, -2 * std::numbers::pi * static_cast<double>(k) * t / 512));
    }
    magnitude[k] = std::abs(x);
  }
  std::size_t best = 0;
  double best_value = -1;
  for (std::size_t m = 0; m < 64; ++m) {
    double e = 0;
    for (std::size_t k = 0; k < 257; ++k) e += bank.at(m, k) * magnitude[k];
    EXPECT_NEAR(f.at(10, m), std::log(e == 0 ? 1e-6 : e), 2e-3 * (1 + std::abs(std::log(e == 0 ? 1e-6 : e))))
        << "band " << m;
    if (e > best_value) {
      best_value = e;
      best = m;
    }
  }
  EXPECT_EQ(std::max_element(f.row(10), f.row(10) + 64) - f.row(10), static_cast<std::ptrdiff_t>(best));
}

TEST(LogMel400, ResamplesOtherRatesTo16k) {
  const auto at16 = compute_log_mel_400(cosine(1000.0, 16000, 32000, 0.3), 16000);
  const auto at44 = compute_log_mel_400(cosine(1000.0, 44100, 88200, 0.3), 44100);
  ASSERT_EQ(at16.rows, at44.rows);
  for (std::size_t m = 0; m < 64; ++m) EXPECT_NEAR(at44.at(50, m), at16.at(50, m), 0.05) << "band " << m;
}

TEST(LogMel512, ShapeAndFloorFollowTheDefinition) {
  const auto f = compute_log_mel_512(std::vector<float>(44100, 0.0f), 44100);
  EXPECT_EQ(f.cols, 128u);
  EXPECT_EQ(f.rows, 1u + 44100u / 512u);  // centred frames
  for (float v : f.values) ASSERT_FLOAT_EQ(v, std::log(1e-10f));
  const auto g = compute_log_mel_512(std::vector<float>(48000, 0.01f), 48000);
  EXPECT_EQ(g.rows, 1u + 48000u / 512u);
}

TEST(LogMel512, ToneLevelIsAnalytic) {
  // 44100 * 200 / 2048 Hz is bin 200 exactly: power (A sum(w) / 2)^2, Hann neighbours a quarter.
  const double amplitude = 0.2;
  const int rate = 44100;
  const auto f = compute_log_mel_512(cosine(rate * 200.0 / 2048, rate, 44100, amplitude), rate);
  MelFilterbankParams p;
  p.sample_rate = rate;
  p.n_fft = 2048;
  p.n_mels = 128;
  const auto bank = mel_filterbank(p);
  const double peak = amplitude * 1024.0 / 2;  // sum of a periodic Hann of 2048 is 1024
  std::size_t best = 0;
  for (std::size_t m = 1; m < 128; ++m) if (bank.at(m, 200) > bank.at(best, 200)) best = m;
  const double expected = bank.at(best, 199) * peak * peak / 4 + bank.at(best, 200) * peak * peak +
                          bank.at(best, 201) * peak * peak / 4;
  EXPECT_NEAR(f.at(20, best), std::log(expected), 1e-3);
}

}  // namespace
}  // namespace zsm
