#pragma once
// Flow-graph node "raw_audio_mel": RawVideoJob -> RawAudio. Decodes the video's audio (native
// rate, mono), puts it on the video's clock (sample 0 at the first video frame's presentation
// time: audio that starts later is padded with silence, earlier audio is cut), cuts it to the
// video's duration, and computes the two PATS log-mel features. The file is read once: the video's
// clock comes from its packets, demuxed beside the audio (media/audio_decoder).
// A video without an audio stream, or with less audio than one window, is not a failure: `status`
// is kAbsent and says why. Never throws: any other problem is a failed `status` ("<file>: is
// truncated or damaged ...").
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nodes/raw_video_job.h"
#include "core/array2d.h"
#include "core/outcome_status.h"

namespace zsm {

inline constexpr int kRawSpeechRate = 16000;  // of RawAudio::speech: PATS' audio rate, and an AAC one

struct RawAudio {
  std::size_t index = 0;
  std::optional<Array2D<float>> log_mel_400;
  std::optional<Array2D<float>> log_mel_512;
  int native_sample_rate = 0;
  double seconds = 0;         // audio length after alignment and cutting
  // The aligned speech at kRawSpeechRate (sample 0 = the first video frame), for the interval's
  // audio file (nodes/raw_interval_writer_node.h); empty when the video has none.
  std::vector<float> speech;
  OutcomeStatus status;       // kOk, kAbsent (no log-mels, and why), or a failure
};

class RawAudioNode {
 public:
  static constexpr const char* kName = "raw_audio_mel";
  // keep_speech: fill RawAudio::speech (resampled to kRawSpeechRate), for the interval's audio file.
  explicit RawAudioNode(bool keep_speech = true) : keep_speech_(keep_speech) {}
  RawAudio operator()(const RawVideoJob& job) const;

 private:
  bool keep_speech_ = true;
};

}  // namespace zsm
