#include "media/kaldi_fbank.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "media/mel_filterbank.h"
#include "media/stft.h"

namespace zsm {
namespace {

double kaldi_mel(double hz) { return 1127.0 * std::log(1.0 + hz / 700.0); }

int round_up_to_power_of_two(int n) {
  int p = 1;
  while (p < n) p <<= 1;
  return p;
}

struct FrameGeometry {
  int sample_rate;
  int length;  // samples per frame
  int shift;
  int padded;  // FFT size
};

FrameGeometry geometry(int sample_rate, const KaldiFbankOptions& o) {
  FrameGeometry g{};
  g.sample_rate = sample_rate;
  g.length = static_cast<int>(static_cast<double>(sample_rate) * 0.001 * o.frame_length_ms);
  g.shift = static_cast<int>(static_cast<double>(sample_rate) * 0.001 * o.frame_shift_ms);
  if (sample_rate <= 0 || g.length <= 0 || g.shift <= 0)
    throw std::invalid_argument("kaldi_fbank: sample rate, frame length and shift must be positive");
  g.padded = o.round_to_power_of_two ? round_up_to_power_of_two(g.length) : g.length;
  return g;
}

// Kaldi's MelBanks: triangles on the 1127 ln(1 + f / 700) scale over the first padded / 2 bins
// (the Nyquist bin gets no weight).
SparseFilterbank kaldi_mel_banks(const FrameGeometry& g, const KaldiFbankOptions& o) {
  const double nyquist = 0.5 * g.sample_rate;
  const double high = o.high_freq > 0 ? o.high_freq : nyquist + o.high_freq;
  if (o.low_freq < 0 || o.low_freq >= nyquist || high <= 0 || high > nyquist || high <= o.low_freq)
    throw std::invalid_argument("kaldi_fbank: bad frequency range " + std::to_string(o.low_freq) + ".." +
                                std::to_string(high) + " Hz for sample rate " + std::to_string(g.sample_rate));
  if (o.num_mel_bins < 3) throw std::invalid_argument("kaldi_fbank: need at least 3 mel bins");
  const int num_fft_bins = g.padded / 2;
  const double bin_width = static_cast<double>(g.sample_rate) / g.padded;
  const double mel_low = kaldi_mel(o.low_freq);
  const double mel_high = kaldi_mel(high);
  const double delta = (mel_high - mel_low) / (o.num_mel_bins + 1);
  SparseFilterbank bank;
  bank.n_bins = g.padded / 2 + 1;
  bank.bands.resize(static_cast<std::size_t>(o.num_mel_bins));
  for (int b = 0; b < o.num_mel_bins; ++b) {
    const double left = mel_low + b * delta;
    const double center = mel_low + (b + 1) * delta;
    const double right = mel_low + (b + 2) * delta;
    int first = -1;
    std::vector<float> w;
    for (int i = 0; i < num_fft_bins; ++i) {
      const double mel = kaldi_mel(bin_width * i);
      if (mel > left && mel < right) {
        const double weight = mel <= center ? (mel - left) / (center - left) : (right - mel) / (right - center);
        if (first < 0) first = i;
        w.resize(static_cast<std::size_t>(i - first + 1), 0.0f);
        w.back() = static_cast<float>(weight);
      }
    }
    // Kaldi replicates an HTK quirk in htk_mode: with a low cut-off above 0 Hz the first band's
    // lowest FFT bin gets no weight.
    if (o.htk_mode && b == 0 && mel_low != 0.0 && !w.empty()) w[0] = 0.0f;
    // A band narrower than one FFT bin (128 bands at 16 kHz with a 512-point FFT has a few) covers
    // no bin: Kaldi's binary refuses, torchaudio.compliance.kaldi.fbank (what AST models were
    // trained on) keeps it with energy 0, i.e. log(epsilon). We do as torchaudio.
    auto& band = bank.bands[static_cast<std::size_t>(b)];
    band.first_bin = first < 0 ? 0 : first;
    band.weights = std::move(w);
  }
  return bank;
}

}  // namespace

KaldiFbankOptions htk_hcopy_fbank_options(double low_freq) {
  KaldiFbankOptions o;
  o.num_mel_bins = 23;
  o.dither = 0.0;
  o.preemph_coeff = 0.0;
  o.window = WindowKind::kHamming;
  o.remove_dc_offset = false;
  o.round_to_power_of_two = true;
  o.low_freq = low_freq;
  o.high_freq = 0.0;
  o.htk_compat = true;
  o.htk_mode = true;
  o.use_energy = false;
  return o;
}

int kaldi_frame_count(long n_samples, int sample_rate, const KaldiFbankOptions& o) {
  const FrameGeometry g = geometry(sample_rate, o);
  if (o.snip_edges) {
    if (n_samples < g.length) return 0;
    return static_cast<int>(1 + (n_samples - g.length) / g.shift);
  }
  return static_cast<int>((n_samples + g.shift / 2) / g.shift);
}

Array2D<float> kaldi_fbank(const std::vector<float>& samples, int sample_rate, const KaldiFbankOptions& o) {
  if (o.dither != 0.0) throw std::invalid_argument("kaldi_fbank: only dither 0 is supported (deterministic output)");
  const FrameGeometry g = geometry(sample_rate, o);
  const SparseFilterbank bank = kaldi_mel_banks(g, o);
  const long n = static_cast<long>(samples.size());
  const int frames = kaldi_frame_count(n, sample_rate, o);
  const std::size_t n_mels = bank.bands.size();
  const std::size_t cols = n_mels + (o.use_energy ? 1 : 0);
  const std::size_t mel_offset = o.use_energy && !o.htk_compat ? 1 : 0;
  Array2D<float> out(static_cast<std::size_t>(std::max(frames, 0)), cols);

  // A symmetric window for every kind (Kaldi: "hanning" and "hamming" divide by length - 1).
  const std::vector<float> window = make_window(o.window, g.length, false);
  RealFft fft(g.padded);
  float* in = fft.input();
  std::vector<double> frame(static_cast<std::size_t>(g.length));
  std::vector<float> spectrum(static_cast<std::size_t>(g.padded / 2 + 1));
  constexpr double kEpsilon = std::numeric_limits<float>::epsilon();

  for (int t = 0; t < frames; ++t) {
    // Extract (Kaldi's ExtractWindow): snip_edges frames start at t * shift; otherwise frames are
    // centred at t * shift + shift / 2 and samples outside are reflected (-1 - j, 2n - 1 - j).
    const long start = o.snip_edges ? static_cast<long>(t) * g.shift
                                    : static_cast<long>(t) * g.shift + g.shift / 2 - g.length / 2;
    for (int k = 0; k < g.length; ++k) {
      long j = start + k;
      while (j < 0 || j >= n) {
        if (j < 0) j = -j - 1;
        if (j >= n) j = 2 * n - 1 - j;
      }
      frame[static_cast<std::size_t>(k)] = static_cast<double>(samples[static_cast<std::size_t>(j)]) * o.input_scale;
    }
    if (o.remove_dc_offset) {
      double mean = 0.0;
      for (double v : frame) mean += v;
      mean /= g.length;
      for (double& v : frame) v -= mean;
    }
    double log_energy = 0.0;
    auto energy_of = [&] {
      double e = 0.0;
      for (double v : frame) e += v * v;
      return std::log(std::max(e, kEpsilon));
    };
    if (o.use_energy && o.raw_energy) log_energy = energy_of();
    if (o.preemph_coeff != 0.0) {
      for (int k = g.length - 1; k > 0; --k)
        frame[static_cast<std::size_t>(k)] -= o.preemph_coeff * frame[static_cast<std::size_t>(k - 1)];
      frame[0] -= o.preemph_coeff * frame[0];
    }
    for (int k = 0; k < g.length; ++k) frame[static_cast<std::size_t>(k)] *= window[static_cast<std::size_t>(k)];
    if (o.use_energy && !o.raw_energy) log_energy = energy_of();
    if (o.use_energy && o.energy_floor > 0.0) log_energy = std::max(log_energy, std::log(o.energy_floor));

    for (int k = 0; k < g.length; ++k) in[k] = static_cast<float>(frame[static_cast<std::size_t>(k)]);
    for (int k = g.length; k < g.padded; ++k) in[k] = 0.0f;
    const std::complex<float>* x = fft.forward();
    for (std::size_t k = 0; k < spectrum.size(); ++k) {
      const double p2 = static_cast<double>(x[k].real()) * x[k].real() + static_cast<double>(x[k].imag()) * x[k].imag();
      spectrum[k] = static_cast<float>(o.use_power ? p2 : std::sqrt(p2));
    }

    float* row = out.row(static_cast<std::size_t>(t));
    for (std::size_t m = 0; m < n_mels; ++m) {
      const auto& band = bank.bands[m];
      double e = 0.0;
      for (std::size_t k = 0; k < band.weights.size(); ++k)
        e += static_cast<double>(band.weights[k]) * spectrum[static_cast<std::size_t>(band.first_bin) + k];
      if (o.htk_mode && e < 1.0) e = 1.0;
      if (o.use_log_fbank) e = std::log(std::max(e, kEpsilon));
      row[mel_offset + m] = static_cast<float>(e);
    }
    if (o.use_energy) row[o.htk_compat ? n_mels : 0] = static_cast<float>(log_energy);
  }
  return out;
}

}  // namespace zsm
