#pragma once
// One video frame of OpenPose's output in memory: the people detected, each as BODY_25 body and
// 21-point hands in image pixels (the JSON reader is storage/openpose_json.h).
#include <vector>

namespace zsm {

inline constexpr int kBody25Keypoints = 25;
inline constexpr int kOpenPoseHandKeypoints = 21;

// One person: keypoints as flat (x, y, confidence) triples in image pixels; confidence 0 means
// "not detected" (OpenPose writes x = y = 0 then). A hand OpenPose did not run on is all zeros.
struct OpenPosePerson {
  std::vector<float> body;        // 25 * 3 (BODY_25)
  std::vector<float> hand_left;   // 21 * 3
  std::vector<float> hand_right;  // 21 * 3
};

struct OpenPoseFrame {
  std::vector<OpenPosePerson> people;
};

}  // namespace zsm
