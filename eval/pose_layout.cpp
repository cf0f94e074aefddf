#include "eval/pose_layout.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "pose/pats_skeleton.h"
#include "core/pats_interval.h"

namespace zsm {

std::vector<std::size_t> joint_positions_except(const std::vector<int>& joints, const std::vector<int>& excluded) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < joints.size(); ++k)
    if (std::find(excluded.begin(), excluded.end(), joints[k]) == excluded.end()) out.push_back(k);
  return out;
}

std::vector<std::size_t> xy_columns(const std::vector<std::size_t>& positions, std::size_t joint_count) {
  std::vector<std::size_t> out(positions);
  for (std::size_t k : positions) out.push_back(joint_count + k);
  return out;
}

Array2D<double> pats_pose_from_subset(const Array2D<double>& pose, const std::vector<int>& joints) {
  const std::size_t J = joints.size();
  if (pose.cols != 2 * J)
    throw Error("pose array has " + std::to_string(pose.cols) + " columns, expected 2 x " + std::to_string(J) +
                " joints");
  Array2D<double> out(pose.rows, static_cast<std::size_t>(kPatsPoseColumns), 0.0);
  for (std::size_t t = 0; t < pose.rows; ++t)
    for (std::size_t k = 0; k < J; ++k) {
      out.at(t, static_cast<std::size_t>(pats_x_column(joints[k]))) = pose.at(t, k);
      out.at(t, static_cast<std::size_t>(pats_y_column(joints[k]))) = pose.at(t, J + k);
    }
  return out;
}

Array2D<double> subset_from_pats_pose(const Array2D<double>& pose, const std::vector<int>& joints, std::size_t frames) {
  if (pose.cols != static_cast<std::size_t>(kPatsPoseColumns))
    throw Error("pose array has " + std::to_string(pose.cols) + " columns, expected " + std::to_string(kPatsPoseColumns));
  if (pose.rows < frames)
    throw Error("pose array has " + std::to_string(pose.rows) + " frames, expected at least " + std::to_string(frames));
  const std::size_t J = joints.size();
  Array2D<double> out(frames, 2 * J);
  for (std::size_t t = 0; t < frames; ++t)
    for (std::size_t k = 0; k < J; ++k) {
      out.at(t, k) = pose.at(t, static_cast<std::size_t>(pats_x_column(joints[k])));
      out.at(t, J + k) = pose.at(t, static_cast<std::size_t>(pats_y_column(joints[k])));
    }
  return out;
}

}  // namespace zsm
