#pragma once
// The two PATS audio features, exactly as /work/shared/docs/pats-format.md defines them
// (librosa semantics, Slaney mel scale).
#include <vector>

#include "core/array2d.h"

namespace zsm {

// log_mel_400: resampled to 16 kHz when needed; n_fft 512, hop 160, periodic Hann window of 400
// centred in the frame, center=False; magnitude; 64 bands 125..7500 Hz, no normalisation;
// zeros -> 1e-6; natural log. Output (frames, 64); frames = 1 + (n - 512) / 160 (0 if n < 512).
Array2D<float> compute_log_mel_400(const std::vector<float>& audio, int sample_rate);

// log_mel_512: native rate; n_fft 2048, hop 512, center with reflect padding; power 2; 128 bands
// 0..sr/2, Slaney normalisation; zeros -> 1e-10; natural log. Output (frames, 128),
// frames = 1 + n / 512.
Array2D<float> compute_log_mel_512(const std::vector<float>& audio, int sample_rate);

}  // namespace zsm
