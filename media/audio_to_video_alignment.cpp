#include "media/audio_to_video_alignment.h"

#include <cmath>
#include <cstddef>

namespace zsm {

std::vector<float> align_audio_to_video(const std::vector<float>& samples, int sample_rate, double audio_start,
                                        double video_start, double duration) {
  const double offset = audio_start - video_start;  // > 0: audio starts after the first frame
  const auto shift = static_cast<long long>(std::llround(offset * sample_rate));
  std::vector<float> out;
  if (shift >= 0) {
    out.assign(static_cast<std::size_t>(shift), 0.0f);
    out.insert(out.end(), samples.begin(), samples.end());
  } else if (static_cast<std::size_t>(-shift) < samples.size()) {
    out.assign(samples.begin() + static_cast<std::ptrdiff_t>(-shift), samples.end());
  }
  if (duration > 0) {
    const auto keep = static_cast<std::size_t>(std::llround(duration * sample_rate));
    if (out.size() > keep) out.resize(keep);
  }
  return out;
}

}  // namespace zsm
