#pragma once
// Drawing a PATS pose (52 joints) onto an image: a plain OpenCV kernel, used for the synthetic
// corpus' videos and for overlays. Everything is a setting: colour per bone, line widths (body
// and fingers apart), which joints to draw, and a scale/offset from pose pixels to image pixels.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "pose/pats_skeleton.h"
#include "core/array2d.h"

namespace zsm {

// A pose coordinate beyond this many pixels is on no picture (a wild value in a file): it is not
// drawn, and the canvas fit leaves it out.
inline constexpr double kNoPicturePixels = 1e6;

struct SkeletonDrawStyle {
  // Colour (BGR) of the bone from each joint's parent to the joint, and of the joint's dot.
  std::array<cv::Scalar, kPatsSkeletonJoints> bone_colour = default_bone_colours();
  int body_line_width = 4;    // bones between the 12 body joints (0..9, 10, 31)
  int finger_line_width = 2;  // bones of the 40 finger joints
  int joint_radius = 4;       // 0: no dots
  // Joints to draw (empty: all 52). A bone is drawn when both its ends are in the subset.
  std::vector<int> joints;
  // Image pixel = pose pixel * scale + offset.
  double scale = 1.0;
  cv::Point2d offset{0, 0};
  bool antialiased = true;

  // Right arm and hand warm (red/orange), left arm and hand cool (blue/cyan), head green.
  static std::array<cv::Scalar, kPatsSkeletonJoints> default_bone_colours();
};

// Absolute joint positions in pose pixels (x[j], y[j]). A joint whose x or y is not finite is
// skipped, and so are its bones.
void draw_pats_skeleton(cv::Mat& image, const std::array<double, kPatsSkeletonJoints>& x,
                        const std::array<double, kPatsSkeletonJoints>& y, const SkeletonDrawStyle& style);

// Frame `frame` of a (T, 104) PATS pose array. `relative` true: the PATS pose/data convention
// (joint 0 absolute, others relative to it); false: every joint absolute.
void draw_pats_pose_frame(cv::Mat& image, const Array2D<double>& pose, std::size_t frame, const SkeletonDrawStyle& style,
                          bool relative = true);

}  // namespace zsm
