#include "pose/generated_pose_completion.h"

#include <string>

#include "core/error.h"
#include "pose/pats_skeleton.h"

namespace zsm {

std::vector<double> mean_pose_frame(const Array2D<double>& pose) {
  std::vector<double> mean(pose.cols, 0.0);
  for (std::size_t t = 0; t < pose.rows; ++t)
    for (std::size_t c = 0; c < pose.cols; ++c) mean[c] += pose.at(t, c);
  if (pose.rows > 0)
    for (auto& m : mean) m /= static_cast<double>(pose.rows);
  return mean;
}

Array2D<double> complete_generated_pose(const Array2D<float>& generated, const std::vector<int>& joints,
                                        const std::vector<double>& rest, const Array2D<double>& neck) {
  const std::size_t T = generated.rows, J = joints.size();
  constexpr auto kCols = static_cast<std::size_t>(2 * kPatsSkeletonJoints);
  if (generated.cols != 2 * J || rest.size() != kCols || neck.cols != kCols || neck.rows < T)
    throw Error("complete_generated_pose: generated (" + std::to_string(T) + ", " + std::to_string(generated.cols) + ") for " +
                std::to_string(J) + " joints, rest " + std::to_string(rest.size()) + " values, neck (" + std::to_string(neck.rows) +
                ", " + std::to_string(neck.cols) + ")");
  // Column of each PATS joint in `generated`, -1 when not generated.
  std::vector<int> slot(kPatsSkeletonJoints, -1);
  for (std::size_t j = 0; j < J; ++j) {
    if (joints[j] < 1 || joints[j] >= kPatsSkeletonJoints)
      throw Error("complete_generated_pose: joint " + std::to_string(joints[j]) + " is not a generated PATS joint (1..51)");
    slot[static_cast<std::size_t>(joints[j])] = static_cast<int>(j);
  }
  // Nearest generated ancestor of each joint (-1: none, the joint stays at rest relative to the neck).
  std::vector<int> anchor(kPatsSkeletonJoints, -1);
  for (int j = 1; j < kPatsSkeletonJoints; ++j) {
    int p = kPatsParents[static_cast<std::size_t>(j)];
    while (p > 0 && slot[static_cast<std::size_t>(p)] < 0) p = kPatsParents[static_cast<std::size_t>(p)];
    anchor[static_cast<std::size_t>(j)] = p > 0 ? p : -1;
  }
  Array2D<double> out(T, kCols);
  for (std::size_t t = 0; t < T; ++t) {
    // Generated joints first, then the others from their anchors (anchors are generated joints).
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      const auto x = static_cast<std::size_t>(pats_x_column(j)), y = static_cast<std::size_t>(pats_y_column(j));
      const int s = slot[static_cast<std::size_t>(j)];
      if (j == 0) {
        out.at(t, x) = neck.at(t, x);
        out.at(t, y) = neck.at(t, y);
      } else if (s >= 0) {
        out.at(t, x) = generated.at(t, static_cast<std::size_t>(s));
        out.at(t, y) = generated.at(t, J + static_cast<std::size_t>(s));
      }
    }
    for (int j = 1; j < kPatsSkeletonJoints; ++j) {
      if (slot[static_cast<std::size_t>(j)] >= 0) continue;
      const auto x = static_cast<std::size_t>(pats_x_column(j)), y = static_cast<std::size_t>(pats_y_column(j));
      const int a = anchor[static_cast<std::size_t>(j)];
      if (a < 0) {
        out.at(t, x) = rest[x];
        out.at(t, y) = rest[y];
      } else {
        const auto ax = static_cast<std::size_t>(pats_x_column(a)), ay = static_cast<std::size_t>(pats_y_column(a));
        out.at(t, x) = out.at(t, ax) + rest[x] - rest[ax];
        out.at(t, y) = out.at(t, ay) + rest[y] - rest[ay];
      }
    }
  }
  return out;
}

}  // namespace zsm
