#pragma once
// The 52-joint PATS skeleton (docs/pats-format.md): names, parents for drawing, and the joint
// subset the model uses. Column layout of pose/*: columns 0..51 are x, 52..103 are y.
#include <array>
#include <string>
#include <vector>

namespace zsm {

namespace pats_joint {
inline constexpr int kNeck = 0, kRShoulder = 1, kRElbow = 2, kRWrist = 3, kLShoulder = 4, kLElbow = 5,
                     kLWrist = 6, kNose = 7, kREye = 8, kLEye = 9, kLHandRoot = 10, kRHandRoot = 31;
}

inline constexpr int kPatsSkeletonJoints = 52;

// Parent of each joint (-1 for the root), for drawing bones.
inline constexpr std::array<int, kPatsSkeletonJoints> kPatsParents = {
    -1, 0,  1,  2,  0,  4,  5,  0,  7,  7,  6,  10, 11, 12, 13, 10, 15, 16, 17, 10, 19, 20, 21, 10, 23, 24,
    25, 10, 27, 28, 29, 3,  31, 32, 33, 34, 31, 36, 37, 38, 31, 40, 41, 42, 31, 44, 45, 46, 31, 48, 49, 50};

std::string pats_joint_name(int joint);

// Our reading of the paper's "11 joints that represent upper body and arm joints": the 12
// non-finger joints (0..9, 10, 31) less the neck, which is the root and always 0 in relative
// coordinates.
std::vector<int> default_model_joints();

// Column of joint j's x and y in a (T, 104) PATS pose array.
inline constexpr int pats_x_column(int joint) { return joint; }
inline constexpr int pats_y_column(int joint) { return kPatsSkeletonJoints + joint; }

}  // namespace zsm
