#pragma once
// PATS pose conventions as kernels on (T, 104) row-major arrays.
#include "storage/array2d.h"

namespace zsm {

inline constexpr double kPatsShoulderWidth = 167.0;

// pose/normalize from pose/data: every joint but 0 scaled per frame by
// 167 / length(RShoulder - Neck); joint 0 (the neck's absolute position) left as is.
// A frame whose shoulder length is zero (not detected) is scaled by the nearest valid frame's
// factor, or 1 when there is none.
Array2D<double> normalize_pats_pose(const Array2D<double>& pose_data);

// Absolute pixel coordinates -> PATS relative convention (joint 0 absolute, others relative to
// the neck) and back.
Array2D<double> absolute_to_pats_relative(const Array2D<double>& absolute);
Array2D<double> pats_relative_to_absolute(const Array2D<double>& relative);

}  // namespace zsm
