#pragma once
// Decoding any audio FFmpeg handles (wav, mp3, AAC in mp4, MP2 in MPEG-PS, Opus in webm, ...) to
// mono float samples through libswresample.
#include <optional>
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

// The clock of the video an audio track belongs to, for putting the audio on it
// (media/audio_to_video_alignment).
struct VideoStart {
  std::optional<double> first_seconds;  // its first frame's time, as VideoFrame::pts_seconds; none when
                                        // the file has no video stream or it cannot be read
  double duration_seconds = 0;          // as VideoDecoder::duration_seconds; 0 when unknown
};
// decode_audio at the native rate, and from the same read of the file the video's start: the video
// stream's packets are demuxed beside the audio, not decoded (they are decoded, up to the first frame,
// only when some carry no time, as in MPEG-PS). Throws as decode_audio.
DecodedAudio decode_audio_and_video_start(const std::string& path, VideoStart& video);

}  // namespace zsm
