#pragma once
// Content features of a stretch of frames, for nearest-neighbour retrieval (the retrieval
// baseline of the evaluation): the mean text/bert row and the mean log-mel value per mel bin over
// the frames, each block centred over its own dimensions and scaled to unit length (so the two
// weigh the same and the distance between two vectors is a function of their correlations),
// then concatenated. Inputs are the model's per-frame buffers (model/interval_features.h):
// text (T, text_dim) and mel (T, mel_window_frames * mel_bins), frame-major windows.
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// Frames [first, first + count) (clipped to T). An empty text or mel array leaves its block out.
// Error when mel.cols is not a multiple of mel_bins or the two have different frame counts.
std::vector<double> content_features(const Array2D<float>& text, const Array2D<float>& mel, std::size_t mel_bins,
                                     std::size_t first, std::size_t count);

// One vector per window of `window_frames` consecutive frames from frame 0 (the last window may be
// shorter), in order.
std::vector<std::vector<double>> content_feature_windows(const Array2D<float>& text, const Array2D<float>& mel,
                                                         std::size_t mel_bins, std::size_t window_frames);

}  // namespace zsm
