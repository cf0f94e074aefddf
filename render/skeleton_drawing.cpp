#include "render/skeleton_drawing.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace zsm {
namespace {

bool is_body_joint(int j) { return j < pats_joint::kLHandRoot || j == pats_joint::kRHandRoot || j == pats_joint::kLHandRoot; }

}  // namespace

std::array<cv::Scalar, kPatsSkeletonJoints> SkeletonDrawStyle::default_bone_colours() {
  std::array<cv::Scalar, kPatsSkeletonJoints> c;
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    cv::Scalar s;
    if (j == pats_joint::kNose || j == pats_joint::kREye || j == pats_joint::kLEye) s = cv::Scalar(60, 180, 60);
    else if (j >= pats_joint::kRShoulder && j <= pats_joint::kRWrist) s = cv::Scalar(40, 40, 220);
    else if (j >= pats_joint::kLShoulder && j <= pats_joint::kLWrist) s = cv::Scalar(220, 90, 30);
    else if (j >= pats_joint::kRHandRoot) s = cv::Scalar(40, 150, 250);   // right hand: orange
    else if (j >= pats_joint::kLHandRoot) s = cv::Scalar(230, 200, 60);   // left hand: cyan
    else s = cv::Scalar(80, 80, 80);
    c[static_cast<std::size_t>(j)] = s;
  }
  return c;
}

void draw_pats_skeleton(cv::Mat& image, const std::array<double, kPatsSkeletonJoints>& x,
                        const std::array<double, kPatsSkeletonJoints>& y, const SkeletonDrawStyle& style) {
  std::array<bool, kPatsSkeletonJoints> on{};
  if (style.joints.empty()) on.fill(true);
  for (int j : style.joints)
    if (j >= 0 && j < kPatsSkeletonJoints) on[static_cast<std::size_t>(j)] = true;
  std::array<cv::Point, kPatsSkeletonJoints> p{};
  constexpr int kShift = 4;  // sub-pixel precision of cv::line
  constexpr double kOne = 1 << kShift;
  for (std::size_t j = 0; j < static_cast<std::size_t>(kPatsSkeletonJoints); ++j) {
    if (!std::isfinite(x[j]) || !std::isfinite(y[j])) {
      on[j] = false;
      continue;
    }
    const double px = x[j] * style.scale + style.offset.x, py = y[j] * style.scale + style.offset.y;
    if (std::abs(px) > kNoPicturePixels || std::abs(py) > kNoPicturePixels) {
      on[j] = false;
      continue;
    }
    p[j] = cv::Point(static_cast<int>(std::lround(px * kOne)), static_cast<int>(std::lround(py * kOne)));
  }
  const int line_type = style.antialiased ? cv::LINE_AA : cv::LINE_8;
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const int parent = kPatsParents[jj];
    if (parent < 0 || !on[jj] || !on[static_cast<std::size_t>(parent)]) continue;
    const int width = is_body_joint(j) ? style.body_line_width : style.finger_line_width;
    if (width <= 0) continue;
    cv::line(image, p[static_cast<std::size_t>(parent)], p[jj], style.bone_colour[jj], width, line_type, kShift);
  }
  if (style.joint_radius > 0)
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!on[jj]) continue;
      const int r = is_body_joint(j) ? style.joint_radius : std::max(1, style.joint_radius / 2);
      cv::circle(image, p[jj], r << kShift, style.bone_colour[jj], cv::FILLED, line_type, kShift);
    }
}

void draw_pats_pose_frame(cv::Mat& image, const Array2D<double>& pose, std::size_t frame, const SkeletonDrawStyle& style,
                          bool relative) {
  std::array<double, kPatsSkeletonJoints> x{}, y{};
  const double* row = pose.row(frame);
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    x[jj] = row[pats_x_column(j)];
    y[jj] = row[pats_y_column(j)];
    if (relative && j > 0) {
      x[jj] += row[pats_x_column(0)];
      y[jj] += row[pats_y_column(0)];
    }
  }
  draw_pats_skeleton(image, x, y, style);
}

}  // namespace zsm
