#include "nodes/raw_audio_node.h"

#include <exception>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "media/audio_to_video_alignment.h"
#include "media/pats_features.h"
#include "media/resample.h"

namespace zsm {

RawAudio RawAudioNode::operator()(const RawVideoJob& job) const {
  RawAudio r;
  r.index = job.index;
  try {
    // One read of the file: the audio decoded, the video's packets demuxed for its clock (first
    // frame time and duration). When the video cannot be read the pose node reports it; the audio
    // then keeps its own clock.
    DecodedAudio audio;
    VideoStart video;
    try {
      audio = decode_audio_and_video_start(job.video_path, video);
    } catch (const MissingStreamError&) {
      r.status = OutcomeStatus::absent_because(kName, "the video has no audio stream");
      return r;
    }
    const auto samples = align_audio_to_video(audio.samples, audio.sample_rate, audio.start_seconds,
                                              video.first_seconds.value_or(audio.start_seconds),
                                              video.duration_seconds);
    r.native_sample_rate = audio.sample_rate;
    r.seconds = audio.sample_rate > 0 ? static_cast<double>(samples.size()) / audio.sample_rate : 0.0;
    r.log_mel_400 = compute_log_mel_400(samples, audio.sample_rate);
    r.log_mel_512 = compute_log_mel_512(samples, audio.sample_rate);
    if (keep_speech_) r.speech = audio.sample_rate == kRawSpeechRate ? samples : resample_audio(samples, audio.sample_rate, kRawSpeechRate);
    if (r.log_mel_400->rows == 0) {
      r.log_mel_400.reset();
      r.log_mel_512.reset();
      r.status = OutcomeStatus::absent_because(kName, "the audio is shorter than one log_mel_400 window (512 samples at 16 kHz)");
    }
  } catch (const std::exception& e) {
    r.status = OutcomeStatus::from_exception(kName, e);
  }
  return r;
}

}  // namespace zsm
