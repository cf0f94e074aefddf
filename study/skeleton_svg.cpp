#include "study/skeleton_svg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "pose/pats_skeleton.h"

namespace zsm {

std::string skeleton_svg(const std::vector<double>& frame, const std::vector<int>& joints, int width, int height) {
  if (frame.size() != 2 * kPatsSkeletonJoints) throw std::invalid_argument("skeleton_svg: a frame has 104 values");
  auto known = [&](int j) { return j >= 0 && j < kPatsSkeletonJoints && std::isfinite(frame[pats_x_column(j)]) && std::isfinite(frame[pats_y_column(j)]); };
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int j : joints)
    if (known(j)) {
      x0 = std::min(x0, frame[pats_x_column(j)]);
      x1 = std::max(x1, frame[pats_x_column(j)]);
      y0 = std::min(y0, frame[pats_y_column(j)]);
      y1 = std::max(y1, frame[pats_y_column(j)]);
    }
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"skeleton\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height << "\" role=\"img\" aria-label=\"the 2-D upper-body skeleton\">";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"#000\"/>";
  if (x1 >= x0) {
    const double margin = 0.15;
    const double scale = std::min(width * (1 - 2 * margin) / std::max(1.0, x1 - x0), height * (1 - 2 * margin) / std::max(1.0, y1 - y0));
    const double ox = (width - scale * (x1 - x0)) / 2, oy = (height - scale * (y1 - y0)) / 2;
    auto px = [&](int j) { return ox + scale * (frame[pats_x_column(j)] - x0); };
    auto py = [&](int j) { return oy + scale * (frame[pats_y_column(j)] - y0); };
    svg.setf(std::ios::fixed);
    svg.precision(1);
    const std::vector<int> drawn(joints.begin(), joints.end());
    auto is_drawn = [&](int j) { return std::find(drawn.begin(), drawn.end(), j) != drawn.end() && known(j); };
    for (int j : drawn) {
      const int p = kPatsParents[static_cast<std::size_t>(j)];
      if (!is_drawn(j) || p < 0 || !is_drawn(p)) continue;
      svg << "<line x1=\"" << px(p) << "\" y1=\"" << py(p) << "\" x2=\"" << px(j) << "\" y2=\"" << py(j)
          << "\" stroke=\"#ff00ff\" stroke-width=\"4\" stroke-linecap=\"round\"/>";
    }
    const std::map<int, const char*> names = {{pats_joint::kNeck, "neck"},          {pats_joint::kRShoulder, "right shoulder"},
                                              {pats_joint::kRElbow, "right elbow"}, {pats_joint::kRWrist, "right wrist"},
                                              {pats_joint::kLShoulder, "left shoulder"}, {pats_joint::kLElbow, "left elbow"},
                                              {pats_joint::kLWrist, "left wrist"},  {pats_joint::kNose, "nose"}};
    for (int j : drawn) {
      if (!is_drawn(j)) continue;
      svg << "<circle cx=\"" << px(j) << "\" cy=\"" << py(j) << "\" r=\"4\" fill=\"#fff\"/>";
      const auto name = names.find(j);
      if (name != names.end())
        svg << "<text x=\"" << px(j) + 6 << "\" y=\"" << py(j) - 6 << "\" fill=\"#fff\" font-size=\"12\">" << name->second << "</text>";
    }
  }
  svg << "</svg>";
  return svg.str();
}

}  // namespace zsm
