#pragma once
// Decoding any audio FFmpeg handles (wav, mp3, AAC in mp4, MP2 in MPEG-PS, Opus in webm, ...) to
// mono float samples through libswresample.
#include <string>
#include <vector>

namespace zsm {

struct DecodedAudio {
  std::vector<float> samples;  // mono, nominally in [-1, 1]
  int sample_rate = 0;
  double start_seconds = 0;    // presentation time of the first sample, relative to the container's
                               // start (as ffmpeg counts): > 0 when the audio starts late
  double duration_seconds() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

// Decodes the best audio stream of `path`, mixed down to mono, resampled to `target_rate`
// (0 = the stream's native rate). Throws zsm::InputError naming the file: a MissingStreamError
// ("has no audio stream") for a file without audio (callers catch that type); otherwise its problem() starts with
// "does not exist", "is not a media file FFmpeg can open", "is truncated or damaged" or
// "codec X is not supported by this FFmpeg build".
DecodedAudio decode_audio(const std::string& path, int target_rate = 0);

}  // namespace zsm
