// OpenPose --write_json frames (storage/openpose_json.h), parsed from memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "storage/openpose_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const zsm::OpenPoseFrame frame = zsm::parse_openpose_frame(text, "fuzz_keypoints.json");
    for (const auto& person : frame.people) {
      // The documented shapes: every reader of a frame relies on them.
      if (person.body.size() != zsm::kBody25Keypoints * 3 ||
          person.hand_left.size() != zsm::kOpenPoseHandKeypoints * 3 ||
          person.hand_right.size() != zsm::kOpenPoseHandKeypoints * 3)
        __builtin_trap();
    }
  } catch (const zsm::Error&) {
  }
  return 0;
}
