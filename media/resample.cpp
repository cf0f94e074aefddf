#include "media/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "media/libav_raii.h"
#include "media/swr_setup.h"

namespace zsm {

std::vector<float> resample_audio(const std::vector<float>& samples, int from_rate, int to_rate) {
  if (from_rate <= 0 || to_rate <= 0)
    throw std::invalid_argument("resample_audio: rates must be positive, got " + std::to_string(from_rate) +
                                " -> " + std::to_string(to_rate));
  if (from_rate == to_rate || samples.empty()) return samples;
  const AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  media::SwrContextPtr swr = media::make_float_resampler(mono, AV_SAMPLE_FMT_FLT, from_rate, to_rate);

  const auto expected = static_cast<std::size_t>(
      std::llround(static_cast<double>(samples.size()) * to_rate / from_rate));
  std::vector<float> out(expected + 64, 0.0f);
  std::size_t produced = 0;
  auto run = [&](const float* in, int n) {
    const int capacity = swr_get_out_samples(swr.get(), n);
    if (capacity <= 0) return 0;
    if (produced + static_cast<std::size_t>(capacity) > out.size()) out.resize(produced + static_cast<std::size_t>(capacity));
    auto* dst = reinterpret_cast<uint8_t*>(out.data() + produced);
    const auto* src = reinterpret_cast<const uint8_t*>(in);
    const int got = swr_convert(swr.get(), &dst, capacity, in ? &src : nullptr, n);
    if (got < 0) throw std::runtime_error("resample_audio: swr_convert: " + media::av_error_text(got));
    produced += static_cast<std::size_t>(got);
    return got;
  };
  constexpr std::size_t kChunk = 1 << 16;
  for (std::size_t i = 0; i < samples.size(); i += kChunk) {
    const std::size_t n = std::min(kChunk, samples.size() - i);
    run(samples.data() + i, static_cast<int>(n));
  }
  while (run(nullptr, 0) > 0) {
  }
  out.resize(expected, 0.0f);  // pads with zeros in the unlikely case swr gave fewer
  if (produced < expected) std::fill(out.begin() + static_cast<std::ptrdiff_t>(produced), out.end(), 0.0f);
  return out;
}

}  // namespace zsm
