#include "pose/pose_normalization.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "pose/pats_skeleton.h"
#include "core/pats_interval.h"

namespace zsm {

namespace {

// 167 / length(shoulder - Neck) per frame, 0 where the shoulder is not detected (length 0).
std::vector<double> raw_shoulder_scales(const Array2D<double>& pose_data, int shoulder) {
  std::vector<double> scale(pose_data.rows, 0.0);
  const auto x = static_cast<std::size_t>(pats_x_column(shoulder));
  const auto y = static_cast<std::size_t>(pats_y_column(shoulder));
  for (std::size_t t = 0; t < pose_data.rows; ++t) {
    const double len = std::hypot(pose_data.at(t, x), pose_data.at(t, y));  // relative to the neck
    scale[t] = len > 1e-9 ? kPatsShoulderWidth / len : 0.0;
  }
  return scale;
}

bool any_positive(const std::vector<double>& v) {
  for (double x : v)
    if (x > 0) return true;
  return false;
}

}  // namespace

ShoulderScaleSource pats_shoulder_scale_source(const Array2D<double>& pose_data) {
  if (any_positive(raw_shoulder_scales(pose_data, pats_joint::kRShoulder))) return ShoulderScaleSource::kRight;
  if (any_positive(raw_shoulder_scales(pose_data, pats_joint::kLShoulder))) return ShoulderScaleSource::kLeft;
  return ShoulderScaleSource::kNone;
}

std::vector<double> pats_shoulder_scales(const Array2D<double>& pose_data) {
  const std::size_t T = pose_data.rows;
  std::vector<double> scale = raw_shoulder_scales(pose_data, pats_joint::kRShoulder);
  if (!any_positive(scale)) scale = raw_shoulder_scales(pose_data, pats_joint::kLShoulder);
  // Fill undetected frames from the nearest valid one.
  int last = -1;
  for (std::size_t t = 0; t < T; ++t) {
    if (scale[t] > 0) {
      if (last < 0)
        for (std::size_t u = 0; u < t; ++u) scale[u] = scale[t];
      last = static_cast<int>(t);
    } else if (last >= 0) {
      scale[t] = scale[static_cast<std::size_t>(last)];
    }
  }
  if (last < 0) std::fill(scale.begin(), scale.end(), 1.0);
  return scale;
}

Array2D<double> normalize_pats_pose(const Array2D<double>& pose_data) {
  const std::size_t T = pose_data.rows;
  const std::vector<double> scale = pats_shoulder_scales(pose_data);
  Array2D<double> out = pose_data;
  const auto x0 = static_cast<std::size_t>(pats_x_column(0));
  const auto y0 = static_cast<std::size_t>(pats_y_column(0));
  for (std::size_t t = 0; t < T; ++t)
    for (std::size_t c = 0; c < out.cols; ++c)
      if (c != x0 && c != y0) out.at(t, c) *= scale[t];
  return out;
}

Array2D<double> pats_normalized_to_source_pixels(const Array2D<double>& normalized, const Array2D<double>& source_pose_data) {
  if (normalized.cols != static_cast<std::size_t>(kPatsPoseColumns) || source_pose_data.cols != static_cast<std::size_t>(kPatsPoseColumns) ||
      source_pose_data.rows < normalized.rows)
    throw Error("pose in the source's frame: the pose is (" + std::to_string(normalized.rows) + ", " + std::to_string(normalized.cols) +
                "), the source's pose/data (" + std::to_string(source_pose_data.rows) + ", " + std::to_string(source_pose_data.cols) +
                "); expected (T, 104) and at least T source frames");
  const std::vector<double> scale = pats_shoulder_scales(source_pose_data);
  const auto x0 = static_cast<std::size_t>(pats_x_column(0));
  const auto y0 = static_cast<std::size_t>(pats_y_column(0));
  Array2D<double> out = normalized;
  for (std::size_t t = 0; t < out.rows; ++t)
    for (std::size_t c = 0; c < out.cols; ++c)
      out.at(t, c) = (c == x0 || c == y0) ? source_pose_data.at(t, c) : out.at(t, c) / scale[t];
  return out;
}

Array2D<double> absolute_to_pats_relative(const Array2D<double>& absolute) {
  Array2D<double> out = absolute;
  for (std::size_t t = 0; t < out.rows; ++t)
    for (int j = 1; j < kPatsSkeletonJoints; ++j) {
      out.at(t, static_cast<std::size_t>(pats_x_column(j))) -= absolute.at(t, static_cast<std::size_t>(pats_x_column(0)));
      out.at(t, static_cast<std::size_t>(pats_y_column(j))) -= absolute.at(t, static_cast<std::size_t>(pats_y_column(0)));
    }
  return out;
}

Array2D<double> pats_relative_to_absolute(const Array2D<double>& relative) {
  Array2D<double> out = relative;
  for (std::size_t t = 0; t < out.rows; ++t)
    for (int j = 1; j < kPatsSkeletonJoints; ++j) {
      out.at(t, static_cast<std::size_t>(pats_x_column(j))) += relative.at(t, static_cast<std::size_t>(pats_x_column(0)));
      out.at(t, static_cast<std::size_t>(pats_y_column(j))) += relative.at(t, static_cast<std::size_t>(pats_y_column(0)));
    }
  return out;
}

}  // namespace zsm
