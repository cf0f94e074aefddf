#pragma once
// Kaldi-compatible log mel filter bank (kaldi/src/feat/feature-fbank.cc; torchaudio.compliance.
// kaldi.fbank), the input an Audio Spectrogram Transformer takes (128 bins, 25 ms, 10 ms).
// Kaldi works on int16-scaled samples: kaldi_fbank multiplies the [-1, 1] input by 32768.
#include <vector>

#include "media/window.h"
#include "core/array2d.h"

namespace zsm {

struct KaldiFbankOptions {
  int num_mel_bins = 128;
  double frame_length_ms = 25.0;
  double frame_shift_ms = 10.0;
  WindowKind window = WindowKind::kPovey;  // kHann, kHamming (symmetric), kPovey, kRectangular
  bool snip_edges = true;      // false: frames centred at shift * t with reflected edges
  double dither = 0.0;         // only 0 is supported (deterministic)
  double low_freq = 20.0;
  double high_freq = 0.0;      // <= 0: nyquist + high_freq
  bool use_energy = false;     // prepend log energy as column 0
  bool raw_energy = true;      // energy before windowing/pre-emphasis
  double energy_floor = 0.0;
  bool htk_compat = false;     // energy (if any) goes last instead of first
  bool remove_dc_offset = true;
  double preemph_coeff = 0.97;
  bool round_to_power_of_two = true;
  bool use_power = true;       // power spectrum; false = magnitude
  bool use_log_fbank = true;
  bool htk_mode = false;       // floor mel energies at 1.0 as HTK does (Kaldi's mel_opts.htk_mode)
  float input_scale = 32768.0f;  // multiply input samples by this (int16 range, as Kaldi reads wav)
};

// Output (frames, num_mel_bins [+1 with use_energy]).
Array2D<float> kaldi_fbank(const std::vector<float>& samples, int sample_rate,
                           const KaldiFbankOptions& options = {});

// The options Kaldi's own feature-fbank-test.cc sets to reproduce HTK HCopy (fbank1.conf /
// fbank2.conf in the fixtures): 23 bins, Hamming, no pre-emphasis or DC removal, htk_mode, given
// low frequency (0 resp. 25 Hz).
KaldiFbankOptions htk_hcopy_fbank_options(double low_freq);

// Number of frames for n samples (Kaldi's NumFrames).
int kaldi_frame_count(long n_samples, int sample_rate, const KaldiFbankOptions& options);

}  // namespace zsm
