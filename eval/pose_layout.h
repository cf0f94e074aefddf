#pragma once
// The model's pose arrays: (T, 2J) in pose/normalize units, column k the x of joint joints[k] and
// column J + k its y (model/interval_features.h). These helpers translate between that layout,
// PATS joint ids and the full (T, 104) PATS layout the behaviour metrics read.
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// The joints Mix-StAGE leaves out of L1 and PCK, as evaluate does: neck, nose and eyes.
inline std::vector<int> mix_stage_masked_joints() { return {0, 7, 8, 9}; }

// Positions k in `joints` (PATS ids of the array's joints) whose joint is not in `excluded`.
std::vector<std::size_t> joint_positions_except(const std::vector<int>& joints, const std::vector<int>& excluded);

// Columns of those positions: their x columns, then their y columns (k and J + k).
std::vector<std::size_t> xy_columns(const std::vector<std::size_t>& positions, std::size_t joint_count);

// (T, 2J) -> (T, 104): joint joints[k] gets columns k and J + k; every other joint stays 0.
// Throws Error when pose.cols != 2 * joints.size().
Array2D<double> pats_pose_from_subset(const Array2D<double>& pose, const std::vector<int>& joints);

// (T, 104) -> (frames, 2J): the first `frames` rows of the PATS layout, joint joints[k] in columns k
// and J + k. Throws Error when pose.cols != 104 or pose.rows < frames.
Array2D<double> subset_from_pats_pose(const Array2D<double>& pose, const std::vector<int>& joints, std::size_t frames);

}  // namespace zsm
