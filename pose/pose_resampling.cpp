#include "pose/pose_resampling.h"

#include <cmath>
#include <stdexcept>

#include "pose/pats_skeleton.h"

namespace zsm {

std::size_t resampled_frame_count(double span_seconds, double fps) {
  if (!(span_seconds >= 0) || !(fps > 0)) return 0;
  return static_cast<std::size_t>(std::floor(span_seconds * fps + 1e-6)) + 1;
}

PoseSequence resample_pose_sequence(const PoseSequence& src, double fps) {
  const std::size_t N = src.frames();
  if (N == 0) return make_pose_sequence(0);
  for (std::size_t i = 1; i < N; ++i)
    if (!(src.times[i] > src.times[i - 1])) throw std::invalid_argument("pose timestamps must increase");
  const double t0 = src.times.front();
  const std::size_t T = resampled_frame_count(src.times.back() - t0, fps);
  PoseSequence out = make_pose_sequence(T);
  const double eps = 1e-9;
  std::size_t i = 0;  // source frame at or before the output time
  for (std::size_t t = 0; t < T; ++t) {
    const double time = t0 + static_cast<double>(t) / fps;
    out.times[t] = time;
    while (i + 1 < N && src.times[i + 1] <= time + eps) ++i;
    const bool exact = std::abs(src.times[i] - time) <= eps || i + 1 == N;
    const std::size_t a = i, b = exact ? i : i + 1;
    const double w = exact ? 0.0 : (time - src.times[a]) / (src.times[b] - src.times[a]);
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const auto cx = static_cast<std::size_t>(pats_x_column(j)), cy = static_cast<std::size_t>(pats_y_column(j));
      if (!src.known.at(a, jj) || !src.known.at(b, jj)) continue;
      out.known.at(t, jj) = 1;
      out.xy.at(t, cx) = (1 - w) * src.xy.at(a, cx) + w * src.xy.at(b, cx);
      out.xy.at(t, cy) = (1 - w) * src.xy.at(a, cy) + w * src.xy.at(b, cy);
      const double ca = src.confidence.at(a, cx), cb = src.confidence.at(b, cx);
      const double c = (ca > 0 && cb > 0) ? (1 - w) * ca + w * cb : 0.0;
      out.confidence.at(t, cx) = c;
      out.confidence.at(t, cy) = c;
    }
  }
  return out;
}

}  // namespace zsm
