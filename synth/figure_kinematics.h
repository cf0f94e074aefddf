#pragma once
// The stick figure of the synthetic corpus: from a few body parameters per frame (neck position,
// orientation, wrist targets in body units, finger extension) to the 52 PATS joints in absolute
// image pixels, with two-link arm inverse kinematics and fingers that follow the wrists.
#include <array>

#include "pose/pats_skeleton.h"

namespace zsm::synth {

// A point in body units: x outward from the body's midline (toward the arm's own side), y down
// from the neck; one unit is half the shoulder width.
struct BodyPoint {
  double x = 0;
  double y = 0;
};

struct HandShape {
  std::array<double, 5> extension{0.5, 0.5, 0.5, 0.5, 0.5};  // thumb, index, middle, ring, little: 0 curled, 1 straight
  double wrist_flex = 0;                                       // radians, bends the hand off the forearm line
};

struct FigureFrame {
  double neck_x = 640, neck_y = 250;  // pixels
  double unit_px = 80;                // pixels per body unit
  double tilt_rad = 0;                // shoulder line tilt
  double turn = 0;                    // turn about the vertical axis (radians)
  double nod = 0;                     // head dip, body units
  std::array<BodyPoint, 2> wrist{};   // [0] right arm, [1] left arm
  std::array<double, 2> elbow_out{0.5, 0.5};
  std::array<HandShape, 2> hand{};
};

// Absolute pixel coordinates of the 52 PATS joints.
struct FigureJoints {
  std::array<double, kPatsSkeletonJoints> x{};
  std::array<double, kPatsSkeletonJoints> y{};
};

FigureJoints pose_figure(const FigureFrame& frame);

}  // namespace zsm::synth
