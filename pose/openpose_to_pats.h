#pragma once
// OpenPose BODY_25 + hands -> the 52 PATS joints (docs/pats-format.md): PATS 0..6 = BODY_25 1..7
// (neck, right arm, left arm), 7 = BODY_25 0 (nose), 8 = 15 (REye), 9 = 16 (LEye),
// 10..30 = hand_left 0..20, 31..51 = hand_right 0..20. Coordinates stay absolute pixels.
#include <array>
#include <vector>

#include "pose/pose_sequence.h"
#include "core/openpose_frame.h"

namespace zsm {

// Where PATS joint j comes from: which OpenPose array and which keypoint in it.
enum class OpenPosePart { kBody, kHandLeft, kHandRight };
struct OpenPoseSource {
  OpenPosePart part;
  int keypoint;
};
OpenPoseSource openpose_source_of_pats_joint(int pats_joint);

// One person into row `row` of `sequence` (xy, confidence, known = confidence > 0). When the neck is
// not detected but both shoulders are, the neck is put at their midpoint (as BODY_25 defines it),
// known with confidence 0, so that the frame keeps its neck-relative joints.
void map_openpose_person(const OpenPosePerson& person, PoseSequence& sequence, std::size_t row);

// Whether any chosen person of `frames` has a hand keypoint detected: false for OpenPose run
// without --hand (its JSON gives empty hand lists or none).
bool any_hand_keypoints(const std::vector<OpenPoseFrame>& frames, const std::vector<int>& chosen);

// For a video with no hand keypoints at all: each hand root (PATS 10 and 31, the hand model's
// wrist, which the model reads) is put at the body's wrist (PATS 6 and 3) where that is known,
// known with confidence 0, like the neck above; the fingers stay unknown.
void hand_roots_from_wrists(PoseSequence& sequence);

// The chosen person of each frame (`chosen[i]` indexes frames[i].people, -1 = nobody) as a
// sequence with the given timestamps. Frames with nobody are all unknown.
PoseSequence map_openpose_track(const std::vector<OpenPoseFrame>& frames, const std::vector<int>& chosen,
                                const std::vector<double>& times);

}  // namespace zsm
