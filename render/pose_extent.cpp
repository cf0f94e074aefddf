#include "render/pose_extent.h"

#include <algorithm>
#include <cmath>

#include "pose/pats_skeleton.h"

namespace zsm {

PoseExtent pose_extent(const Array2D<double>& absolute, cv::Size picture, std::span<const int> joints) {
  PoseExtent e;
  for (std::size_t t = 0; t < absolute.rows; ++t)
    for (const int j : joints) {
      const double x = absolute.at(t, static_cast<std::size_t>(pats_x_column(j)));
      const double y = absolute.at(t, static_cast<std::size_t>(pats_y_column(j)));
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (e.points == 0) {
        e.min_x = e.max_x = x;
        e.min_y = e.max_y = y;
      }
      ++e.points;
      e.min_x = std::min(e.min_x, x);
      e.max_x = std::max(e.max_x, x);
      e.min_y = std::min(e.min_y, y);
      e.max_y = std::max(e.max_y, y);
      if (x < 0 || y < 0 || x >= picture.width || y >= picture.height) ++e.outside;
    }
  return e;
}

}  // namespace zsm
