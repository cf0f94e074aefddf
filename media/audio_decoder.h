#pragma once
// Decoding any audio FFmpeg handles (wav, mp3, AAC in mp4, MP2 in MPEG-PS, Opus in webm, ...) to
// mono float samples through libswresample.
#include <string>
#include <vector>

namespace zsm {

struct DecodedAudio {
  std::vector<float> samples;  // mono, nominally in [-1, 1]
  int sample_rate = 0;
  double start_seconds = 0;    // presentation time of the first sample in the container
  double duration_seconds() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

// Decodes the best audio stream of `path`, mixed down to mono, resampled to `target_rate`
// (0 = the stream's native rate). Throws zsm::InputError naming the file: "has no audio stream",
// "is truncated or damaged", "codec X is not supported by this FFmpeg build", or "is not a media
// file FFmpeg can open".
DecodedAudio decode_audio(const std::string& path, int target_rate = 0);

}  // namespace zsm
