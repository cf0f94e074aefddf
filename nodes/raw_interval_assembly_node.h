#pragma once
// Flow-graph node "raw_interval_assembly": (job, audio, pose, text) of one video, joined ->
// RawAssembledInterval. Puts the modalities into one PATS interval: pose/* from the pose node,
// audio/log_mel_* from the audio node, text/bert and text/tokens aligned to the T pose frames by the
// PATS rule (text/word_piece_alignment); every absent key is listed with its reason, both in the
// outcome and as a "<key>:absent" attribute of the file. Decided on each stage's status kind: a
// failed one fails the video (all of them are in the outcome's failures), an absent one leaves
// its keys out.
#include <optional>
#include <tuple>

#include "nodes/raw_audio_node.h"
#include "nodes/raw_pose_node.h"
#include "nodes/raw_text_node.h"
#include "nodes/raw_video_job.h"
#include "nodes/raw_video_outcome.h"
#include "core/pats_interval.h"

namespace zsm {

using RawVideoParts = std::tuple<RawVideoJob, RawAudio, RawPose, RawText>;

struct RawAssembledInterval {
  RawVideoOutcome outcome;
  std::optional<PatsInterval> interval;  // set when outcome.ok
  std::vector<float> speech;             // RawAudio::speech (kRawSpeechRate), when outcome.ok
};

// A word may start this long after the video's last pose frame (an aligner's rounding). Words later
// get no frame: said in a note, and when they are most of the words the video fails, naming the
// word timings (another recording's, or in milliseconds).
inline constexpr double kWordsPastEndToleranceSeconds = 0.5;

class RawIntervalAssemblyNode {
 public:
  static constexpr const char* kName = "raw_interval_assembly";
  RawAssembledInterval operator()(const RawVideoParts& parts) const;
};

}  // namespace zsm
