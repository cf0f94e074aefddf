#include "pose/pose_gap_filling.h"

#include <vector>

#include "pose/pats_skeleton.h"

namespace zsm {

GapFillReport fill_pose_gaps(PoseSequence& s, const GapFillOptions& options) {
  const std::size_t N = s.frames();
  GapFillReport report;
  std::vector<bool> empty_frame(N, true);
  for (std::size_t t = 0; t < N; ++t)
    for (std::size_t j = 0; j < static_cast<std::size_t>(kPatsSkeletonJoints); ++j)
      if (s.known.at(t, j)) {
        empty_frame[t] = false;
        break;
      }

  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const auto cx = static_cast<std::size_t>(pats_x_column(j)), cy = static_cast<std::size_t>(pats_y_column(j));
    std::size_t t = 0;
    while (t < N) {
      if (s.known.at(t, jj)) {
        ++t;
        continue;
      }
      const std::size_t first = t;  // unknown run [first, end)
      while (t < N && !s.known.at(t, jj)) ++t;
      const std::size_t end = t;
      if (first == 0 || end == N) continue;  // not bounded on both sides
      const std::size_t a = first - 1, b = end;
      const double ta = s.times[a], tb = s.times[b];
      if (!(tb - ta <= options.max_gap_seconds + 1e-9) || tb <= ta) continue;
      for (std::size_t u = first; u < end; ++u) {
        const double w = (s.times[u] - ta) / (tb - ta);
        s.xy.at(u, cx) = (1 - w) * s.xy.at(a, cx) + w * s.xy.at(b, cx);
        s.xy.at(u, cy) = (1 - w) * s.xy.at(a, cy) + w * s.xy.at(b, cy);
        s.confidence.at(u, cx) = 0;
        s.confidence.at(u, cy) = 0;
        s.known.at(u, jj) = 1;
        ++report.joints_filled;
      }
    }
  }
  for (std::size_t t = 0; t < N; ++t)
    if (empty_frame[t] && s.known.at(t, 0)) ++report.frames_filled;
  return report;
}

}  // namespace zsm
