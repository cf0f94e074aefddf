#include "media/frame_orientation.h"

#include <algorithm>
#include <cmath>

namespace zsm {

std::optional<FrameOrientation> orientation_of_display_matrix(const std::int32_t* matrix) {
  const double a = matrix[0], b = matrix[1], c = matrix[3], d = matrix[4];
  const double scale = std::max({std::fabs(a), std::fabs(b), std::fabs(c), std::fabs(d)});
  if (!(scale > 0)) return std::nullopt;
  const auto zero = [&](double v) { return std::fabs(v) < 1e-3 * scale; };
  FrameOrientation o;
  if (zero(b) && zero(c) && !zero(a) && !zero(d)) {  // x stays x: mirrors at most
    o.flip_x = a < 0;
    o.flip_y = d < 0;
    return o;
  }
  if (zero(a) && zero(d) && !zero(b) && !zero(c)) {  // x' from y, y' from x
    o.transpose = true;
    o.flip_x = c < 0;
    o.flip_y = b < 0;
    return o;
  }
  return std::nullopt;
}

std::string describe(const FrameOrientation& o) {
  if (o.transpose) {
    if (o.flip_y && !o.flip_x) return "a 90-degree counterclockwise turn";
    if (o.flip_x && !o.flip_y) return "a 90-degree clockwise turn";
    return o.flip_x ? "a quarter turn and a mirror (about the anti-diagonal)" : "a quarter turn and a mirror (about the diagonal)";
  }
  if (o.flip_x && o.flip_y) return "a 180-degree turn";
  if (o.flip_x) return "a left-right mirror";
  if (o.flip_y) return "a top-bottom mirror";
  return "no change";
}

}  // namespace zsm
