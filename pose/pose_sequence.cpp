#include "pose/pose_sequence.h"

#include "pose/pats_skeleton.h"
#include "pose/pose_normalization.h"

namespace zsm {

PoseSequence make_pose_sequence(std::size_t frames) {
  PoseSequence s;
  s.xy = Array2D<double>(frames, 2 * kPatsSkeletonJoints, 0.0);
  s.confidence = Array2D<double>(frames, 2 * kPatsSkeletonJoints, 0.0);
  s.known = Array2D<std::uint8_t>(frames, kPatsSkeletonJoints, 0);
  s.times.assign(frames, 0.0);
  return s;
}

PatsPoseArrays pose_sequence_to_pats(const PoseSequence& sequence) {
  const std::size_t T = sequence.frames();
  Array2D<double> absolute(T, 2 * kPatsSkeletonJoints, 0.0);
  PatsPoseArrays out;
  out.confidence = Array2D<double>(T, 2 * kPatsSkeletonJoints, 0.0);
  for (std::size_t t = 0; t < T; ++t) {
    if (!sequence.known.at(t, 0)) continue;  // no neck: the frame stays all zeros
    const double nx = sequence.xy.at(t, pats_x_column(0)), ny = sequence.xy.at(t, pats_y_column(0));
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      const auto cx = static_cast<std::size_t>(pats_x_column(j)), cy = static_cast<std::size_t>(pats_y_column(j));
      const bool known = sequence.known.at(t, static_cast<std::size_t>(j)) != 0;
      absolute.at(t, cx) = known ? sequence.xy.at(t, cx) : nx;
      absolute.at(t, cy) = known ? sequence.xy.at(t, cy) : ny;
      out.confidence.at(t, cx) = known ? sequence.confidence.at(t, cx) : 0.0;
      out.confidence.at(t, cy) = known ? sequence.confidence.at(t, cy) : 0.0;
    }
  }
  out.data = absolute_to_pats_relative(absolute);
  // A frame without a neck has absolute zeros everywhere, so its relative values are zeros too.
  out.normalize = normalize_pats_pose(out.data);
  return out;
}

}  // namespace zsm
