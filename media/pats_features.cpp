#include "media/pats_features.h"

#include <cmath>

#include "media/mel_filterbank.h"
#include "media/resample.h"
#include "media/stft.h"

namespace zsm {
namespace {

// One pass over the frames: |STFT|^power -> mel -> (0 -> zero_value) -> natural log, without ever
// holding the linear spectrogram (an hour at 44.1 kHz would be gigabytes).
Array2D<float> log_mel(const std::vector<float>& y, const StftParams& stft_params, int power,
                       const MelFilterbankParams& mel_params, float zero_value) {
  const SparseFilterbank bank = make_sparse(mel_filterbank(mel_params));
  const std::size_t bins = static_cast<std::size_t>(stft_params.n_fft / 2 + 1);
  const std::size_t n_mels = bank.bands.size();
  Array2D<float> out(stft_frame_count(y.size(), stft_params), n_mels);
  std::vector<float> spectrum(bins);
  stft_for_each_frame(y, stft_params, [&](std::size_t t, const std::complex<float>* x) {
    for (std::size_t k = 0; k < bins; ++k) {
      const float p2 = x[k].real() * x[k].real() + x[k].imag() * x[k].imag();
      spectrum[k] = power == 2 ? p2 : std::sqrt(p2);
    }
    float* o = out.row(t);
    for (std::size_t m = 0; m < n_mels; ++m) {
      const auto& band = bank.bands[m];
      const float* s = spectrum.data() + band.first_bin;
      const float* w = band.weights.data();
      const std::size_t len = band.weights.size();
      float acc = 0.0f;
      for (std::size_t k = 0; k < len; ++k) acc += w[k] * s[k];
      o[m] = std::log(acc == 0.0f ? zero_value : acc);
    }
  });
  return out;
}

}  // namespace

Array2D<float> compute_log_mel_400(const std::vector<float>& audio, int sample_rate) {
  constexpr int kRate = 16000;
  StftParams stft_params;
  stft_params.n_fft = 512;
  stft_params.hop_length = 160;
  stft_params.win_length = 400;
  stft_params.window = WindowKind::kHann;
  stft_params.center = false;
  MelFilterbankParams mel_params;
  mel_params.sample_rate = kRate;
  mel_params.n_fft = 512;
  mel_params.n_mels = 64;
  mel_params.fmin = 125.0;
  mel_params.fmax = 7500.0;
  mel_params.htk = false;
  mel_params.norm = MelNorm::kNone;
  if (sample_rate == kRate) return log_mel(audio, stft_params, 1, mel_params, 1e-6f);
  return log_mel(resample_audio(audio, sample_rate, kRate), stft_params, 1, mel_params, 1e-6f);
}

Array2D<float> compute_log_mel_512(const std::vector<float>& audio, int sample_rate) {
  StftParams stft_params;
  stft_params.n_fft = 2048;
  stft_params.hop_length = 512;
  stft_params.win_length = 2048;
  stft_params.window = WindowKind::kHann;
  stft_params.center = true;
  stft_params.pad_mode = PadMode::kReflect;
  MelFilterbankParams mel_params;
  mel_params.sample_rate = sample_rate;
  mel_params.n_fft = 2048;
  mel_params.n_mels = 128;
  mel_params.fmin = 0.0;
  mel_params.fmax = sample_rate / 2.0;
  mel_params.htk = false;
  mel_params.norm = MelNorm::kSlaney;
  return log_mel(audio, stft_params, 2, mel_params, 1e-10f);
}

}  // namespace zsm
