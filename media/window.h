#pragma once
// Analysis windows (scipy.signal.get_window / Kaldi semantics).
#include <vector>

namespace zsm {

enum class WindowKind {
  kHann,         // 0.5 - 0.5 cos(2 pi n / N)
  kHamming,      // 0.54 - 0.46 cos(2 pi n / N)
  kPovey,        // Kaldi: (0.5 - 0.5 cos(2 pi n / (L - 1)))^0.85
  kRectangular,
};

// A window of `length` samples. periodic = true divides by length (librosa's fftbins=True),
// false by length - 1 (symmetric, as Kaldi and HTK use). kPovey is always symmetric.
std::vector<float> make_window(WindowKind kind, int length, bool periodic = true);

// Centres `window` in a frame of `n_fft` samples with zeros on both sides (librosa.util.pad_center:
// left padding (n_fft - length) / 2). Throws std::invalid_argument when length > n_fft.
std::vector<float> pad_window_center(const std::vector<float>& window, int n_fft);

}  // namespace zsm
