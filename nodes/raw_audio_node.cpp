#include "nodes/raw_audio_node.h"

#include <cmath>
#include <exception>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "media/pats_features.h"
#include "media/video_decoder.h"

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

RawAudio RawAudioNode::operator()(const RawVideoJob& job) const {
  RawAudio r;
  r.index = job.index;
  try {
    DecodedAudio audio;
    try {
      audio = decode_audio(job.video_path);
    } catch (const MissingStreamError&) {
      r.absent_reason = "the video has no audio stream";
      return r;
    }
    // The video's clock: first frame time and duration (when the video cannot be read the pose node
    // reports it; the audio then keeps its own clock).
    double video_start = audio.start_seconds, duration = 0;
    try {
      VideoDecoderOptions o;
      o.threads = 1;
      o.convert_to_bgr = false;
      VideoDecoder video(job.video_path, o);
      VideoFrame f;
      if (video.next(f)) video_start = f.pts_seconds;
      duration = video.duration_seconds();
    } catch (const InputError&) {
    }
    const auto samples = align_audio_to_video(audio.samples, audio.sample_rate, audio.start_seconds, video_start,
                                              duration);
    r.native_sample_rate = audio.sample_rate;
    r.seconds = audio.sample_rate > 0 ? static_cast<double>(samples.size()) / audio.sample_rate : 0.0;
    r.log_mel_400 = compute_log_mel_400(samples, audio.sample_rate);
    r.log_mel_512 = compute_log_mel_512(samples, audio.sample_rate);
    if (r.log_mel_400->rows == 0) {
      r.log_mel_400.reset();
      r.log_mel_512.reset();
      r.absent_reason = "the audio is shorter than one log_mel_400 window (512 samples at 16 kHz)";
    }
  } catch (const std::exception& e) {
    r.error = std::string(kName) + ": " + e.what();
  }
  return r;
}

}  // namespace zsm
