#pragma once
// Which of the people OpenPose found in each frame is the main speaker, followed consistently
// across frames: the first frame with anyone picks the most prominent person (largest and most
// central), every later frame the person whose neck is nearest to the speaker's last known neck,
// provided it moved less than a fraction of the speaker's size. When nobody is near enough the
// frame has no speaker (a gap, to be filled by interpolation when short); after a long absence the
// most prominent person is picked again.
#include <vector>

#include "core/openpose_frame.h"

namespace zsm {

struct SpeakerTrackingOptions {
  int image_width = 0;   // 0 = unknown: centrality is then not used
  int image_height = 0;
  // A candidate is the speaker when its neck moved at most this fraction of the speaker's size
  // (diagonal of its keypoints' bounding box) since the last frame it was seen.
  double max_jump_fraction = 0.5;
  // After this many consecutive frames without the speaker, pick the most prominent person anew.
  int reacquire_after_frames = 15;
};

// Index into frames[i].people of the speaker in each frame, -1 where there is none. People with
// no detected body keypoint are never chosen.
std::vector<int> track_main_speaker(const std::vector<OpenPoseFrame>& frames,
                                    const SpeakerTrackingOptions& options = {});

// The person's anchor: its neck when detected, else the mean of its detected body keypoints.
// False when no body keypoint is detected.
bool person_anchor(const OpenPosePerson& person, double& x, double& y);
// Diagonal of the bounding box of the person's detected body and hand keypoints (0 if none).
double person_size(const OpenPosePerson& person);

}  // namespace zsm
