#pragma once
// Mel filter banks with librosa.filters.mel semantics (Slaney or HTK mel scale; Slaney area
// normalisation or none), and their application to spectra.
#include <vector>

#include "core/array2d.h"

namespace zsm {

enum class MelNorm { kNone, kSlaney };

struct MelFilterbankParams {
  double sample_rate = 22050;
  int n_fft = 2048;
  int n_mels = 128;
  double fmin = 0;
  double fmax = 0;  // 0 (or negative) = sample_rate / 2
  bool htk = false; // false = Slaney's mel scale (librosa's default)
  MelNorm norm = MelNorm::kSlaney;
};

double hz_to_mel(double hz, bool htk);
double mel_to_hz(double mel, bool htk);

// Weights (n_mels, 1 + n_fft / 2), computed in double as librosa does, stored as float.
Array2D<float> mel_filterbank(const MelFilterbankParams& params);

// A filter bank stored by its non-zero span per band, for fast application.
struct SparseFilterbank {
  struct Band {
    int first_bin = 0;           // index of weights[0]
    std::vector<float> weights;  // contiguous non-zero span
  };
  std::vector<Band> bands;
  int n_bins = 0;
};
SparseFilterbank make_sparse(const Array2D<float>& filterbank);

// out[f][m] = sum_k spectrum[f][k] * bank[m][k]; spectrum is (frames, n_bins), out (frames, n_mels).
Array2D<float> apply_filterbank(const Array2D<float>& spectrum, const SparseFilterbank& bank);

}  // namespace zsm
