// Resampling against the analytic signal: a sine resampled must equal the same sine sampled at
// the new rate (away from the edges, where the filter sees zeros).
#include "media/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zsm {
namespace {

std::vector<float> sine(double freq, int rate, double seconds) {
  std::vector<float> y(static_cast<std::size_t>(seconds * rate));
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = static_cast<float>(0.5 * std::sin(2 * std::numbers::pi * freq * static_cast<double>(i) / rate));
  return y;
}

void check(int from, int to, double freq) {
  const auto in = sine(freq, from, 1.0);
  const auto out = resample_audio(in, from, to);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(std::llround(static_cast<double>(in.size()) * to / from)));
  const auto expected = sine(freq, to, 1.0);
  double worst = 0;
  for (std::size_t i = static_cast<std::size_t>(to / 20); i + static_cast<std::size_t>(to / 20) < out.size(); ++i)
    worst = std::max(worst, static_cast<double>(std::abs(out[i] - expected[i])));
  EXPECT_LT(worst, 1e-3) << from << " -> " << to << " Hz, " << freq << " Hz tone";
}

TEST(Resample, DownTo16kMatchesTheAnalyticSine) { check(44100, 16000, 440.0); }
TEST(Resample, FromOddRates) { check(22050, 16000, 1000.0); }
TEST(Resample, Up) { check(16000, 48000, 3000.0); }

TEST(Resample, RemovesContentAboveTheNewNyquist) {
  const auto in = sine(10000.0, 44100, 1.0);  // above 8 kHz: must vanish at 16 kHz
  const auto out = resample_audio(in, 44100, 16000);
  double energy = 0;
  for (std::size_t i = 800; i + 800 < out.size(); ++i) energy += static_cast<double>(out[i]) * out[i];
  EXPECT_LT(std::sqrt(energy / static_cast<double>(out.size() - 1600)), 1e-3);
}

TEST(Resample, SameRateIsIdentityAndBadRatesThrow) {
  const auto in = sine(440.0, 16000, 0.1);
  EXPECT_EQ(resample_audio(in, 16000, 16000), in);
  EXPECT_TRUE(resample_audio({}, 44100, 16000).empty());
  EXPECT_THROW(resample_audio(in, 0, 16000), std::invalid_argument);
  EXPECT_THROW(resample_audio(in, 16000, -1), std::invalid_argument);
}

}  // namespace
}  // namespace zsm
