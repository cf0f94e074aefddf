#include "eval/behaviour_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pose/pats_skeleton.h"

namespace zsm {

const std::vector<std::string>& behaviour_metric_names() {
  static const std::vector<std::string> names = {"velocity",           "acceleration", "jerk",          "wrist_velocity",
                                                 "wrist_acceleration", "wrist_jerk",   "bbox_perimeter"};
  return names;
}

std::vector<double> behaviour_metric_values(const BehaviourMetrics& m) {
  return {m.velocity, m.acceleration, m.jerk, m.wrist_velocity, m.wrist_acceleration, m.wrist_jerk, m.bbox_perimeter};
}

double mean_derivative_magnitude(const Array2D<double>& pose, const std::vector<int>& joints, int order, double fps) {
  const std::size_t T = pose.rows;
  if (order < 1 || T <= static_cast<std::size_t>(order) || joints.empty()) return 0.0;
  // Binomial coefficients of the k-th forward difference, with alternating signs.
  std::vector<double> coef(static_cast<std::size_t>(order) + 1);
  for (int i = 0; i <= order; ++i) {
    double c = 1;
    for (int k = 0; k < i; ++k) c = c * (order - k) / (k + 1);
    coef[static_cast<std::size_t>(i)] = ((order - i) % 2 == 0 ? 1.0 : -1.0) * c;
  }
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t t = 0; t + static_cast<std::size_t>(order) < T; ++t)
    for (int j : joints) {
      double dx = 0, dy = 0;
      for (int i = 0; i <= order; ++i) {
        const double* row = pose.row(t + static_cast<std::size_t>(i));
        dx += coef[static_cast<std::size_t>(i)] * row[pats_x_column(j)];
        dy += coef[static_cast<std::size_t>(i)] * row[pats_y_column(j)];
      }
      sum += std::hypot(dx, dy);
      ++count;
    }
  return sum / static_cast<double>(count) * std::pow(fps, order);
}

double mean_bounding_box_perimeter(const Array2D<double>& pose, const std::vector<int>& joints) {
  if (pose.rows == 0 || joints.empty()) return 0.0;
  double sum = 0;
  for (std::size_t t = 0; t < pose.rows; ++t) {
    const double* row = pose.row(t);
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (int j : joints) {
      x0 = std::min(x0, row[pats_x_column(j)]);
      x1 = std::max(x1, row[pats_x_column(j)]);
      y0 = std::min(y0, row[pats_y_column(j)]);
      y1 = std::max(y1, row[pats_y_column(j)]);
    }
    sum += 2 * ((x1 - x0) + (y1 - y0));
  }
  return sum / static_cast<double>(pose.rows);
}

BehaviourMetrics compute_behaviour_metrics(const Array2D<double>& pose, const std::vector<int>& joints,
                                           const std::vector<int>& wrists, double fps) {
  BehaviourMetrics m;
  m.velocity = mean_derivative_magnitude(pose, joints, 1, fps);
  m.acceleration = mean_derivative_magnitude(pose, joints, 2, fps);
  m.jerk = mean_derivative_magnitude(pose, joints, 3, fps);
  m.wrist_velocity = mean_derivative_magnitude(pose, wrists, 1, fps);
  m.wrist_acceleration = mean_derivative_magnitude(pose, wrists, 2, fps);
  m.wrist_jerk = mean_derivative_magnitude(pose, wrists, 3, fps);
  m.bbox_perimeter = mean_bounding_box_perimeter(pose, joints);
  return m;
}

BehaviourMetrics metric_distance(const BehaviourMetrics& x, const BehaviourMetrics& t) {
  return {std::abs(x.velocity - t.velocity),
          std::abs(x.acceleration - t.acceleration),
          std::abs(x.jerk - t.jerk),
          std::abs(x.wrist_velocity - t.wrist_velocity),
          std::abs(x.wrist_acceleration - t.wrist_acceleration),
          std::abs(x.wrist_jerk - t.wrist_jerk),
          std::abs(x.bbox_perimeter - t.bbox_perimeter)};
}

}  // namespace zsm
