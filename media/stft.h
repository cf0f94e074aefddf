#pragma once
// Short-time Fourier transform on FFTW3 (single precision), librosa.stft semantics.
// Output layout is (frames, 1 + n_fft / 2), row-major: one spectrum per row (librosa returns the
// transpose). FFTW plans are cached per size and created under a mutex (FFTW planning is not
// thread-safe; executing a plan on new arrays is), so stft may run on many threads at once.
#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

#include "media/window.h"
#include "core/array2d.h"

namespace zsm {

enum class PadMode { kReflect, kConstant };

struct StftParams {
  int n_fft = 2048;
  int hop_length = 0;   // 0 = n_fft / 4
  int win_length = 0;   // 0 = n_fft; a shorter window is centred in the n_fft frame
  WindowKind window = WindowKind::kHann;  // periodic (fftbins=True) as librosa
  bool center = true;   // pad n_fft / 2 on both sides so frame t is centred at t * hop
  PadMode pad_mode = PadMode::kReflect;   // librosa >= 0.10 defaults to constant; PATS used reflect
};

// Number of frames stft gives for n_samples.
std::size_t stft_frame_count(std::size_t n_samples, const StftParams& params);

// Complex STFT, (frames, 1 + n_fft / 2).
Array2D<std::complex<float>> stft(const std::vector<float>& y, const StftParams& params);

// |STFT|^power (power 1 = magnitude, 2 = power spectrum), (frames, 1 + n_fft / 2).
Array2D<float> stft_magnitude(const std::vector<float>& y, const StftParams& params, float power = 1.0f);

// Streaming STFT: calls on_frame(t, bins) for each frame t in order, with the 1 + n_fft / 2 bins
// valid during the call only. Use it when the whole spectrogram would not fit in memory.
void stft_for_each_frame(const std::vector<float>& y, const StftParams& params,
                         const std::function<void(std::size_t, const std::complex<float>*)>& on_frame);

// One real-input FFT of size n (any n; FFTW is fastest for small primes). Each object owns its
// aligned buffers, so give each thread its own; the plan behind it is shared and cached.
class RealFft {
 public:
  explicit RealFft(int n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  int size() const { return n_; }
  float* input() { return in_; }  // n real samples to fill before forward()
  // Transforms input() and returns 1 + n / 2 complex bins (valid until the next call).
  const std::complex<float>* forward();

 private:
  int n_;
  float* in_ = nullptr;
  std::complex<float>* out_ = nullptr;
  void* plan_ = nullptr;  // fftwf_plan, owned by the cache
};

}  // namespace zsm
