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

// The chosen person of each frame (`chosen[i]` indexes frames[i].people, -1 = nobody) as a
// sequence with the given timestamps. Frames with nobody are all unknown.
PoseSequence map_openpose_track(const std::vector<OpenPoseFrame>& frames, const std::vector<int>& chosen,
                                const std::vector<double>& times);

}  // namespace zsm
