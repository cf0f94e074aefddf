#include "media/stft.h"

#include <fftw3.h>

#include <cmath>
#include <map>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace zsm {
namespace {

// FFTW's planner is not thread-safe; fftwf_execute_dft_r2c on new (equally aligned) arrays is.
// Plans are made once per size with FFTW_ESTIMATE (deterministic: the same algorithm every run,
// so features are reproducible bit for bit) and kept until the process exits, when they are
// destroyed and FFTW's planner state freed (LeakSanitizer, scripts/sanitize.sh, otherwise reports
// them: FFTW has no frame pointers, so a suppression by our function's name cannot match).
// A function-local static: every RealFft made after the first plan is destroyed before it.
struct PlanCache {
  std::mutex mutex;
  std::map<int, fftwf_plan> plans;
  ~PlanCache() {
    for (auto& [n, plan] : plans) fftwf_destroy_plan(plan);
    fftwf_cleanup();
  }
};

PlanCache& plan_cache() {
  static PlanCache cache;
  return cache;
}

fftwf_plan cached_r2c_plan(int n) {
  PlanCache& cache = plan_cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  auto& plans = cache.plans;
  auto it = plans.find(n);
  if (it != plans.end()) return it->second;
  float* in = fftwf_alloc_real(static_cast<std::size_t>(n));
  fftwf_complex* out = fftwf_alloc_complex(static_cast<std::size_t>(n / 2 + 1));
  if (in == nullptr || out == nullptr) {
    fftwf_free(in);
    fftwf_free(out);
    throw std::bad_alloc();
  }
  fftwf_plan plan = fftwf_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE);
  fftwf_free(in);
  fftwf_free(out);
  if (plan == nullptr) throw std::runtime_error("FFTW cannot plan a real FFT of size " + std::to_string(n));
  plans.emplace(n, plan);
  return plan;
}

// numpy.pad reflect (edge not repeated), repeated as often as needed for very short inputs.
inline long reflect_index(long j, long n) {
  if (n == 1) return 0;
  const long period = 2 * (n - 1);
  j %= period;
  if (j < 0) j += period;
  return j < n ? j : period - j;
}

}  // namespace

RealFft::RealFft(int n) : n_(n) {
  if (n < 2) throw std::invalid_argument("RealFft: size must be at least 2, got " + std::to_string(n));
  plan_ = cached_r2c_plan(n);
  in_ = fftwf_alloc_real(static_cast<std::size_t>(n));
  out_ = reinterpret_cast<std::complex<float>*>(fftwf_alloc_complex(static_cast<std::size_t>(n / 2 + 1)));
  if (in_ == nullptr || out_ == nullptr) {
    fftwf_free(in_);
    fftwf_free(out_);
    throw std::bad_alloc();
  }
}

RealFft::~RealFft() {
  fftwf_free(in_);
  fftwf_free(out_);
}

const std::complex<float>* RealFft::forward() {
  fftwf_execute_dft_r2c(static_cast<fftwf_plan>(plan_), in_, reinterpret_cast<fftwf_complex*>(out_));
  return out_;
}

namespace {

struct ResolvedStft {
  int n_fft;
  int hop;
  std::vector<float> window;  // n_fft long, zero outside [first, last)
  int first;
  int last;
};

ResolvedStft resolve(const StftParams& p) {
  if (p.n_fft < 2) throw std::invalid_argument("stft: n_fft must be at least 2");
  ResolvedStft r;
  r.n_fft = p.n_fft;
  r.hop = p.hop_length > 0 ? p.hop_length : p.n_fft / 4;
  if (r.hop <= 0) throw std::invalid_argument("stft: hop length must be positive");
  const int win_length = p.win_length > 0 ? p.win_length : p.n_fft;
  if (win_length > p.n_fft)
    throw std::invalid_argument("stft: win_length " + std::to_string(win_length) + " exceeds n_fft " +
                                std::to_string(p.n_fft));
  r.window = pad_window_center(make_window(p.window, win_length, true), p.n_fft);
  r.first = (p.n_fft - win_length) / 2;
  r.last = r.first + win_length;
  return r;
}

}  // namespace

std::size_t stft_frame_count(std::size_t n_samples, const StftParams& params) {
  const int hop = params.hop_length > 0 ? params.hop_length : params.n_fft / 4;
  if (hop <= 0) return 0;
  const std::size_t padded = params.center ? n_samples + 2 * static_cast<std::size_t>(params.n_fft / 2) : n_samples;
  if (n_samples == 0 || padded < static_cast<std::size_t>(params.n_fft)) return 0;
  return 1 + (padded - static_cast<std::size_t>(params.n_fft)) / static_cast<std::size_t>(hop);
}

void stft_for_each_frame(const std::vector<float>& y, const StftParams& params,
                         const std::function<void(std::size_t, const std::complex<float>*)>& on_frame) {
  const ResolvedStft r = resolve(params);
  const std::size_t frames = stft_frame_count(y.size(), params);
  if (frames == 0) return;
  RealFft fft(r.n_fft);
  float* in = fft.input();
  for (int k = 0; k < r.n_fft; ++k) in[k] = 0.0f;
  const long n = static_cast<long>(y.size());
  const long pad = params.center ? r.n_fft / 2 : 0;
  const float* w = r.window.data();
  const float* src = y.data();
  for (std::size_t t = 0; t < frames; ++t) {
    const long start = static_cast<long>(t) * r.hop - pad;  // index into y of frame sample 0
    const long lo = start + r.first;
    const long hi = start + r.last;
    if (lo >= 0 && hi <= n) {
      const float* s = src + start;
      for (int k = r.first; k < r.last; ++k) in[k] = s[k] * w[k];
    } else {
      for (int k = r.first; k < r.last; ++k) {
        const long j = start + k;
        float v = 0.0f;
        if (j >= 0 && j < n)
          v = src[j];
        else if (params.pad_mode == PadMode::kReflect)
          v = src[reflect_index(j, n)];
        in[k] = v * w[k];
      }
    }
    on_frame(t, fft.forward());
  }
}

Array2D<std::complex<float>> stft(const std::vector<float>& y, const StftParams& params) {
  const std::size_t bins = static_cast<std::size_t>(params.n_fft / 2 + 1);
  Array2D<std::complex<float>> out(stft_frame_count(y.size(), params), bins);
  stft_for_each_frame(y, params, [&](std::size_t t, const std::complex<float>* x) {
    std::complex<float>* row = out.row(t);
    for (std::size_t k = 0; k < bins; ++k) row[k] = x[k];
  });
  return out;
}

Array2D<float> stft_magnitude(const std::vector<float>& y, const StftParams& params, float power) {
  const std::size_t bins = static_cast<std::size_t>(params.n_fft / 2 + 1);
  Array2D<float> out(stft_frame_count(y.size(), params), bins);
  stft_for_each_frame(y, params, [&](std::size_t t, const std::complex<float>* x) {
    float* row = out.row(t);
    for (std::size_t k = 0; k < bins; ++k) {
      const float p2 = x[k].real() * x[k].real() + x[k].imag() * x[k].imag();
      row[k] = power == 2.0f ? p2 : power == 1.0f ? std::sqrt(p2) : std::pow(p2, 0.5f * power);
    }
  });
  return out;
}

}  // namespace zsm
