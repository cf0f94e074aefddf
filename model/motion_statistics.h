#pragma once
// How much a batch of pose segments moves, per segment and pose column, whatever the phase of its
// motion: what the motion loss matches (model/README.md "Motion"). Tensors (B, T, C), time on dim 1.
#include <torch/torch.h>

namespace zsm {

// Frame-to-frame differences along time: (B, T, C) -> (B, T - 1, C).
torch::Tensor frame_differences(const torch::Tensor& x);

// Per segment and column: the mean absolute first, second, ... frame differences up to `orders`
// (velocity, acceleration, jerk: how much, how abruptly and how smoothly it moves), then for
// `lags` > 0 the mean |p[t + k] - p[t]| / k at k = 2, 4, ..., 2^lags: how far it moves over longer
// spans, which frame-to-frame jitter cannot fake (an alternation's displacement does not grow with
// k). (B, T, C) -> (B, (orders + lags) x C), the statistics in that order. T must exceed 2^lags
// and `orders`.
torch::Tensor motion_per_segment(const torch::Tensor& poses, int orders, int lags = 0);

}  // namespace zsm
