#pragma once
// OpenPose's per-frame JSON output (--write_json): one <name>_<12-digit frame>_keypoints.json per
// video frame, each listing the people detected in that frame. Only the 2-D BODY_25 body and the
// two 21-point hands are read; face and 3-D keypoints are ignored.
#include <string>
#include <vector>

#include "core/openpose_frame.h"

namespace zsm {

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

// The same, one entry per frame number from the first file's to the last's: "" where the numbering
// skips a frame (OpenPose writes one file per decoded frame, so a missing number is a lost file,
// and the files after it belong one frame later). Files without a frame number: as
// list_openpose_frames. Throws InputError when most numbers have no file or two files share one.
std::vector<std::string> list_openpose_frames_by_number(const std::string& folder);

}  // namespace zsm
