#pragma once
// OpenPose's per-frame JSON output (--write_json): one <name>_<12-digit frame>_keypoints.json per
// video frame, each listing the people detected in that frame. Only the 2-D BODY_25 body and the
// two 21-point hands are read; face and 3-D keypoints are ignored.
#include <string>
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

// Parses one frame's JSON text. `path` only names the source in messages. Throws InputError for
// text that is not JSON, a missing "people" array, or a body that is not BODY_25 (75 numbers:
// COCO's 54 is refused, saying to rerun OpenPose with --model_pose BODY_25). Missing or empty hand
// arrays become zeros (hands not detected).
OpenPoseFrame parse_openpose_frame(const std::string& json_text, const std::string& path);

// Reads and parses one *_keypoints.json file (InputError when it cannot be read).
OpenPoseFrame read_openpose_frame(const std::string& path);

// The *_keypoints.json files of an OpenPose output folder, in frame order (ordered by the frame
// number before "_keypoints.json", not by name). Throws InputError naming the folder when it does
// not exist or holds no such file.
std::vector<std::string> list_openpose_frames(const std::string& folder);

}  // namespace zsm
