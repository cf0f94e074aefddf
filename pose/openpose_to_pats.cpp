#include "pose/openpose_to_pats.h"

#include <cassert>
#include <stdexcept>

#include "pose/pats_skeleton.h"

namespace zsm {

OpenPoseSource openpose_source_of_pats_joint(int j) {
  if (j >= 0 && j <= 6) return {OpenPosePart::kBody, j + 1};
  if (j == 7) return {OpenPosePart::kBody, 0};
  if (j == 8) return {OpenPosePart::kBody, 15};
  if (j == 9) return {OpenPosePart::kBody, 16};
  if (j >= 10 && j <= 30) return {OpenPosePart::kHandLeft, j - 10};
  if (j >= 31 && j <= 51) return {OpenPosePart::kHandRight, j - 31};
  throw std::out_of_range("PATS joint index out of range");
}

void map_openpose_person(const OpenPosePerson& person, PoseSequence& sequence, std::size_t row) {
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const OpenPoseSource src = openpose_source_of_pats_joint(j);
    const std::vector<float>& part = src.part == OpenPosePart::kBody       ? person.body
                                     : src.part == OpenPosePart::kHandLeft ? person.hand_left
                                                                           : person.hand_right;
    const auto k = static_cast<std::size_t>(src.keypoint) * 3;
    assert(k + 2 < part.size());
    const double x = part[k], y = part[k + 1], c = part[k + 2];
    const auto cx = static_cast<std::size_t>(pats_x_column(j)), cy = static_cast<std::size_t>(pats_y_column(j));
    sequence.xy.at(row, cx) = x;
    sequence.xy.at(row, cy) = y;
    sequence.confidence.at(row, cx) = c;
    sequence.confidence.at(row, cy) = c;
    sequence.known.at(row, static_cast<std::size_t>(j)) = c > 0 ? 1 : 0;
  }
  // Neck undetected but both shoulders seen: BODY_25's neck is their midpoint; known, confidence 0.
  const auto rs = static_cast<std::size_t>(pats_joint::kRShoulder), ls = static_cast<std::size_t>(pats_joint::kLShoulder);
  if (!sequence.known.at(row, 0) && sequence.known.at(row, rs) && sequence.known.at(row, ls)) {
    for (const int col : {pats_x_column(0), pats_y_column(0)}) {
      const int off = col - pats_x_column(0);  // 0 for x, 52 for y
      sequence.xy.at(row, static_cast<std::size_t>(col)) =
          0.5 * (sequence.xy.at(row, static_cast<std::size_t>(off + pats_joint::kRShoulder)) +
                 sequence.xy.at(row, static_cast<std::size_t>(off + pats_joint::kLShoulder)));
      sequence.confidence.at(row, static_cast<std::size_t>(col)) = 0;
    }
    sequence.known.at(row, 0) = 1;
  }
}

bool any_hand_keypoints(const std::vector<OpenPoseFrame>& frames, const std::vector<int>& chosen) {
  assert(frames.size() == chosen.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (chosen[i] < 0) continue;
    const OpenPosePerson& p = frames[i].people.at(static_cast<std::size_t>(chosen[i]));
    for (const std::vector<float>* hand : {&p.hand_left, &p.hand_right})
      for (std::size_t k = 2; k < hand->size(); k += 3)
        if ((*hand)[k] > 0) return true;
  }
  return false;
}

void hand_roots_from_wrists(PoseSequence& sequence) {
  for (std::size_t row = 0; row < sequence.xy.rows; ++row)
    for (const auto& [root, wrist] : {std::pair{pats_joint::kLHandRoot, pats_joint::kLWrist}, std::pair{pats_joint::kRHandRoot, pats_joint::kRWrist}}) {
      const auto r = static_cast<std::size_t>(root), w = static_cast<std::size_t>(wrist);
      if (sequence.known.at(row, r) || !sequence.known.at(row, w)) continue;
      for (const auto& [to, from] : {std::pair{pats_x_column(root), pats_x_column(wrist)}, std::pair{pats_y_column(root), pats_y_column(wrist)}}) {
        sequence.xy.at(row, static_cast<std::size_t>(to)) = sequence.xy.at(row, static_cast<std::size_t>(from));
        sequence.confidence.at(row, static_cast<std::size_t>(to)) = 0;
      }
      sequence.known.at(row, r) = 1;
    }
}

PoseSequence map_openpose_track(const std::vector<OpenPoseFrame>& frames, const std::vector<int>& chosen,
                                const std::vector<double>& times) {
  assert(frames.size() == chosen.size() && frames.size() == times.size());
  PoseSequence seq = make_pose_sequence(frames.size());
  seq.times = times;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (chosen[i] < 0) continue;
    map_openpose_person(frames[i].people.at(static_cast<std::size_t>(chosen[i])), seq, i);
  }
  return seq;
}

}  // namespace zsm
