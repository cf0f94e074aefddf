#pragma once
// Sample-rate conversion of mono float audio with libswresample.
#include <vector>

namespace zsm {

// Resamples mono `samples` from `from_rate` to `to_rate` Hz (returned as is when equal).
// Output length is round(n * to_rate / from_rate). Throws std::invalid_argument on rates <= 0.
std::vector<float> resample_audio(const std::vector<float>& samples, int from_rate, int to_rate);

}  // namespace zsm
