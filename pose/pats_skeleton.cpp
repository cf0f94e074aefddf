#include "pose/pats_skeleton.h"

#include <string_view>

namespace zsm {

std::string pats_joint_name(int joint) {
  static constexpr std::array<std::string_view, 12> kBody = {"Neck",     "RShoulder", "RElbow", "RWrist",
                                                             "LShoulder", "LElbow",    "LWrist", "Nose",
                                                             "REye",      "LEye",      "LHandRoot", ""};
  static constexpr std::array<std::string_view, 5> kFingers = {"Thumb", "Index", "Middle", "Ring", "Little"};
  if (joint < 0 || joint >= kPatsSkeletonJoints) return "?";
  if (joint <= 10) return std::string(kBody[static_cast<std::size_t>(joint)]);
  if (joint == 31) return "RHandRoot";
  const bool left = joint < 31;
  const int k = joint - (left ? 11 : 32);
  return std::string(left ? "L" : "R") + std::string(kFingers[static_cast<std::size_t>(k / 4)]) + std::to_string(k % 4 + 1);
}

std::vector<int> default_model_joints() { return {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 31}; }

}  // namespace zsm
