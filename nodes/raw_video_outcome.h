#pragma once
// What the raw ingest did with one video: the message the assembly and writer nodes pass on, and one
// row of RawIngestReport.
#include <cstddef>
#include <string>
#include <vector>

#include "core/outcome_status.h"

namespace zsm {

struct RawVideoOutcome {
  std::size_t index = 0;
  std::string speaker, video_fn, video_path, interval_id, split;
  std::string h5_path;  // set once written
  std::string audio_path;  // the interval's speech (nodes/raw_interval_writer_node.h), once written; empty without audio
  std::vector<OutcomeStatus> failures;  // of the stages that failed it, each naming its node and file
  bool ok() const { return failures.empty(); }
  std::string reason() const { return failure_reason(failures); }  // for people: "raw_pose: <dir>: ..."
  std::vector<std::string> absent;  // "audio/log_mel_400: the video has no audio stream", ...
  std::vector<std::string> notes;   // said as warnings; the video is ingested ("words after the video's end")
  std::size_t frames = 0;           // T, pose frames at 15 fps
  std::size_t source_frames = 0;    // video frames (= OpenPose JSON files)
  std::size_t frames_without_speaker = 0;
  std::size_t frames_filled = 0;    // of those, filled by interpolation
  std::size_t joints_filled = 0;
  std::vector<std::string> unreadable_frames;  // OpenPose JSON files read as no detection, with why
  std::size_t undecodable_frames = 0;  // video packets that decode to no frame (RawPose)
};

}  // namespace zsm
