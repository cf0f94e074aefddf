// Windows against their textbook definitions (scipy.signal.get_window / Kaldi values).
#include "media/window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace zsm {
namespace {

TEST(Window, PeriodicHannAsScipyFftbins) {
  const auto w = make_window(WindowKind::kHann, 4, true);  // scipy.signal.get_window("hann", 4)
  ASSERT_EQ(w.size(), 4u);
  EXPECT_NEAR(w[0], 0.0f, 1e-7);
  EXPECT_NEAR(w[1], 0.5f, 1e-7);
  EXPECT_NEAR(w[2], 1.0f, 1e-7);
  EXPECT_NEAR(w[3], 0.5f, 1e-7);
}

TEST(Window, SymmetricHammingAsNumpy) {
  const auto w = make_window(WindowKind::kHamming, 5, false);  // numpy.hamming(5)
  const float expected[] = {0.08f, 0.54f, 1.0f, 0.54f, 0.08f};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[static_cast<std::size_t>(i)], expected[i], 1e-6);
}

TEST(Window, PoveyIsHannToThePower085) {
  const auto w = make_window(WindowKind::kPovey, 5, true);  // always symmetric
  EXPECT_NEAR(w[0], 0.0f, 1e-7);
  EXPECT_NEAR(w[1], static_cast<float>(std::pow(0.5, 0.85)), 1e-6);
  EXPECT_NEAR(w[2], 1.0f, 1e-7);
}

TEST(Window, PadCenterAsLibrosa) {
  const auto w = pad_window_center({1.0f, 2.0f, 3.0f}, 8);  // left pad (8 - 3) // 2 = 2
  const float expected[] = {0, 0, 1, 2, 3, 0, 0, 0};
  ASSERT_EQ(w.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(w[static_cast<std::size_t>(i)], expected[i]);
  EXPECT_THROW(pad_window_center(std::vector<float>(9, 1.0f), 8), std::invalid_argument);
}

}  // namespace
}  // namespace zsm
