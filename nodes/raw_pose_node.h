#pragma once
// Flow-graph node "raw_pose": RawVideoJob -> RawPose. Reads the video's presentation timestamps
// (from the demuxer's packets: media/video_frame_times, nothing decoded) and its OpenPose JSON folder, checks there is one JSON per
// video frame, follows the main speaker (pose/main_speaker_tracking), maps BODY_25 + hands to the 52
// PATS joints, fills short detection gaps (pose/pose_gap_filling), resamples to 15 fps by timestamp
// and applies the PATS conventions (pose/data, pose/normalize, pose/confidence).
// A frame whose JSON cannot be read (truncated by a full disk or a killed OpenPose run, garbage
// bytes, keypoint lists of the wrong length or type) is a frame with no detection: filled within
// max_gap_seconds like any gap, counted and named in `unreadable_frames`. The video fails only when
// more than max_unreadable_share of its frames are unreadable. When the JSON files are fewer than
// the video's packets and as many as the frames that decode (damaged packets keep a timestamp but
// decode to nothing, and OpenPose numbers what it decodes), the poses follow the decoded frames'
// times and `undecodable_frames` counts the difference.
// Never throws: a missing JSON folder, an undecodable video, mismatched frame counts, too many
// unreadable frames or nobody detected make `status` a failure, naming the file.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/outcome_status.h"
#include "nodes/raw_video_job.h"
#include "pose/pose_sequence.h"

namespace zsm {

struct RawPoseOptions {
  double max_gap_seconds = 0.5;  // longer detection gaps stay unfilled (joints on the neck, confidence 0)
  double fps = 15.0;
  double max_unreadable_share = 0.1;  // unreadable *_keypoints.json files tolerated, as a share of the frames
};

struct RawPose {
  std::size_t index = 0;
  std::optional<PatsPoseArrays> pose;  // (T, 104) each
  std::size_t source_frames = 0;       // video frames = JSON files
  std::size_t frames_without_speaker = 0;  // source frames where the speaker was not found
  std::size_t frames_filled = 0;       // of those, filled by interpolation (confidence 0)
  std::size_t joints_filled = 0;
  std::vector<std::string> unreadable_frames;  // "<file>: <problem>" for each JSON that could not be read
  bool hand_roots_from_wrists = false;  // the JSON has no hand keypoints (OpenPose without --hand): pose/openpose_to_pats.h
  std::size_t undecodable_frames = 0;  // video packets that decode to no frame (damage): the JSON follow the decoded frames
  double source_fps = 0;               // the video's nominal rate
  int width = 0, height = 0;
  OutcomeStatus status;                // kOk (pose is set) or a failure
};

class RawPoseNode {
 public:
  static constexpr const char* kName = "raw_pose";
  explicit RawPoseNode(RawPoseOptions options = {}) : options_(options) {}
  RawPose operator()(const RawVideoJob& job) const;

 private:
  RawPoseOptions options_;
};

}  // namespace zsm
