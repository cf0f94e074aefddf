#pragma once
// PATS pose conventions as kernels on (T, 104) row-major arrays.
#include <vector>

#include "core/array2d.h"

namespace zsm {

inline constexpr double kPatsShoulderWidth = 167.0;

// pose/normalize from pose/data: every joint but 0 scaled per frame by
// 167 / length(RShoulder - Neck); joint 0 (the neck's absolute position) left as is.
// A frame whose shoulder length is zero (not detected) is scaled by the nearest valid frame's
// factor. When no frame has a right shoulder, the left one's length stands in for it (a speaker
// filmed from the side, or cut at the picture's edge); when neither is in any frame, the factor is 1.
Array2D<double> normalize_pats_pose(const Array2D<double>& pose_data);

// The per-frame factors normalize_pats_pose applies (above).
std::vector<double> pats_shoulder_scales(const Array2D<double>& pose_data);

// Which shoulder those factors come from: the right one (PATS' rule), the left one (no frame has a
// right shoulder), or none (no frame has either: the factors are 1).
enum class ShoulderScaleSource { kRight, kLeft, kNone };
ShoulderScaleSource pats_shoulder_scale_source(const Array2D<double>& pose_data);

// The inverse for a pose that lives in another interval's frame: pose/normalize-unit poses
// (T, 104) placed in the pixel frame of `source_pose_data` (a pose/data with at least T rows):
// joint 0 becomes the source's absolute neck of each frame, every other joint is divided by the
// source frame's shoulder factor (pats_shoulder_scales), so it is relative to that neck in the
// source's pixels. normalize_pats_pose of the result gives `normalized` back (joint 0: the source's
// neck). Throws zsm::Error when the shapes do not fit.
Array2D<double> pats_normalized_to_source_pixels(const Array2D<double>& normalized, const Array2D<double>& source_pose_data);

// Absolute pixel coordinates -> PATS relative convention (joint 0 absolute, others relative to
// the neck) and back.
Array2D<double> absolute_to_pats_relative(const Array2D<double>& absolute);
Array2D<double> pats_relative_to_absolute(const Array2D<double>& relative);

}  // namespace zsm
