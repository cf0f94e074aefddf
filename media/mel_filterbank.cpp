#include "media/mel_filterbank.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zsm {
namespace {

// Slaney's Auditory Toolbox scale: linear below 1 kHz, logarithmic above (librosa.hz_to_mel).
constexpr double kFSp = 200.0 / 3.0;
constexpr double kMinLogHz = 1000.0;
constexpr double kMinLogMel = kMinLogHz / kFSp;
const double kLogStep = std::log(6.4) / 27.0;

}  // namespace

double hz_to_mel(double hz, bool htk) {
  if (htk) return 2595.0 * std::log10(1.0 + hz / 700.0);
  if (hz >= kMinLogHz) return kMinLogMel + std::log(hz / kMinLogHz) / kLogStep;
  return hz / kFSp;
}

double mel_to_hz(double mel, bool htk) {
  if (htk) return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0);
  if (mel >= kMinLogMel) return kMinLogHz * std::exp(kLogStep * (mel - kMinLogMel));
  return kFSp * mel;
}

Array2D<float> mel_filterbank(const MelFilterbankParams& p) {
  if (p.sample_rate <= 0 || p.n_fft < 2 || p.n_mels < 1)
    throw std::invalid_argument("mel_filterbank: need sample_rate > 0, n_fft >= 2, n_mels >= 1 (got " +
                                std::to_string(p.sample_rate) + ", " + std::to_string(p.n_fft) + ", " +
                                std::to_string(p.n_mels) + ")");
  const double fmax = p.fmax > 0 ? p.fmax : p.sample_rate / 2.0;
  const auto n_mels = static_cast<std::size_t>(p.n_mels);
  const auto n_bins = static_cast<std::size_t>(1 + p.n_fft / 2);

  // librosa.mel_frequencies(n_mels + 2, fmin, fmax, htk): linspace in mel, back to Hz.
  std::vector<double> mel_f(n_mels + 2);
  const double min_mel = hz_to_mel(p.fmin, p.htk);
  const double max_mel = hz_to_mel(fmax, p.htk);
  const std::size_t num = n_mels + 2;
  const double step = (max_mel - min_mel) / static_cast<double>(num - 1);
  for (std::size_t i = 0; i < num; ++i) {
    // numpy.linspace: start + i * step, with the last point exactly stop.
    const double m = i + 1 == num ? max_mel : min_mel + static_cast<double>(i) * step;
    mel_f[i] = mel_to_hz(m, p.htk);
  }
  std::vector<double> fftfreqs(n_bins);
  for (std::size_t k = 0; k < n_bins; ++k)
    fftfreqs[k] = static_cast<double>(k) * p.sample_rate / static_cast<double>(p.n_fft);

  Array2D<float> weights(n_mels, n_bins, 0.0f);
  for (std::size_t i = 0; i < n_mels; ++i) {
    const double fdiff_lo = mel_f[i + 1] - mel_f[i];
    const double fdiff_hi = mel_f[i + 2] - mel_f[i + 1];
    const double enorm = p.norm == MelNorm::kSlaney ? 2.0 / (mel_f[i + 2] - mel_f[i]) : 1.0;
    float* row = weights.row(i);
    for (std::size_t k = 0; k < n_bins; ++k) {
      const double lower = -(mel_f[i] - fftfreqs[k]) / fdiff_lo;
      const double upper = (mel_f[i + 2] - fftfreqs[k]) / fdiff_hi;
      // librosa stores the triangle as float32, then scales in place (float32 * float64 -> float32).
      const auto w = static_cast<float>(std::max(0.0, std::min(lower, upper)));
      row[k] = p.norm == MelNorm::kSlaney ? static_cast<float>(static_cast<double>(w) * enorm) : w;
    }
  }
  return weights;
}

SparseFilterbank make_sparse(const Array2D<float>& filterbank) {
  SparseFilterbank bank;
  bank.n_bins = static_cast<int>(filterbank.cols);
  bank.bands.resize(filterbank.rows);
  for (std::size_t m = 0; m < filterbank.rows; ++m) {
    const float* row = filterbank.row(m);
    std::size_t first = 0;
    while (first < filterbank.cols && row[first] == 0.0f) ++first;
    std::size_t last = filterbank.cols;
    while (last > first && row[last - 1] == 0.0f) --last;
    bank.bands[m].first_bin = static_cast<int>(first);
    bank.bands[m].weights.assign(row + first, row + last);
  }
  return bank;
}

Array2D<float> apply_filterbank(const Array2D<float>& spectrum, const SparseFilterbank& bank) {
  if (static_cast<int>(spectrum.cols) != bank.n_bins)
    throw std::invalid_argument("apply_filterbank: spectrum has " + std::to_string(spectrum.cols) +
                                " bins, filter bank expects " + std::to_string(bank.n_bins));
  Array2D<float> out(spectrum.rows, bank.bands.size());
  for (std::size_t t = 0; t < spectrum.rows; ++t) {
    const float* s = spectrum.row(t);
    float* o = out.row(t);
    for (std::size_t m = 0; m < bank.bands.size(); ++m) {
      const auto& band = bank.bands[m];
      const float* x = s + band.first_bin;
      float acc = 0.0f;
      for (std::size_t k = 0; k < band.weights.size(); ++k) acc += band.weights[k] * x[k];
      o[m] = acc;
    }
  }
  return out;
}

}  // namespace zsm
