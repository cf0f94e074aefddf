#include "media/window.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace zsm {

std::vector<float> make_window(WindowKind kind, int length, bool periodic) {
  if (length <= 0) throw std::invalid_argument("make_window: length must be positive, got " + std::to_string(length));
  std::vector<float> w(static_cast<std::size_t>(length), 1.0f);
  if (length == 1 || kind == WindowKind::kRectangular) return w;
  const bool symmetric = kind == WindowKind::kPovey || !periodic;
  const double denom = symmetric ? static_cast<double>(length - 1) : static_cast<double>(length);
  const double a = 2.0 * std::numbers::pi / denom;
  for (int n = 0; n < length; ++n) {
    const double c = std::cos(a * n);
    double v = 1.0;
    switch (kind) {
      case WindowKind::kHann: v = 0.5 - 0.5 * c; break;
      case WindowKind::kHamming: v = 0.54 - 0.46 * c; break;
      case WindowKind::kPovey: v = std::pow(0.5 - 0.5 * c, 0.85); break;
      case WindowKind::kRectangular: v = 1.0; break;
    }
    w[static_cast<std::size_t>(n)] = static_cast<float>(v);
  }
  return w;
}

std::vector<float> pad_window_center(const std::vector<float>& window, int n_fft) {
  const auto size = static_cast<std::size_t>(n_fft);
  if (window.size() > size)
    throw std::invalid_argument("pad_window_center: window of " + std::to_string(window.size()) +
                                " samples does not fit in n_fft " + std::to_string(n_fft));
  std::vector<float> out(size, 0.0f);
  const std::size_t left = (size - window.size()) / 2;
  for (std::size_t i = 0; i < window.size(); ++i) out[left + i] = window[i];
  return out;
}

}  // namespace zsm
