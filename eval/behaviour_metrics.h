#pragma once
// Behaviour-dynamics metrics of a pose sequence (paper section 3.3): mean velocity, acceleration
// and jerk over a joint subset, the same over the two wrists only, and the mean bounding-box
// perimeter of the joints. Plain functions on (T, 104) PATS arrays (normally pose/normalize, in
// its pixel units); derivatives by finite differences, times in seconds.
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm {

struct BehaviourMetrics {
  double velocity = 0;           // mean |p[t+1] - p[t]| * fps over joints and frames
  double acceleration = 0;       // mean |second difference| * fps^2
  double jerk = 0;               // mean |third difference| * fps^3
  double wrist_velocity = 0;     // the same over the wrists only
  double wrist_acceleration = 0;
  double wrist_jerk = 0;
  double bbox_perimeter = 0;     // mean over frames of 2 * (width + height) of the joints' box
};

inline constexpr int kBehaviourMetricCount = 7;
// Names in the order of behaviour_metric_values: "velocity", ..., "bbox_perimeter".
const std::vector<std::string>& behaviour_metric_names();
std::vector<double> behaviour_metric_values(const BehaviourMetrics& m);

// Mean magnitude of the k-th finite difference (k = 1, 2, 3) of the joints' 2-D positions,
// times fps^k. 0 when the sequence has k frames or fewer.
double mean_derivative_magnitude(const Array2D<double>& pose, const std::vector<int>& joints, int order, double fps);

// Mean over frames of the perimeter of the joints' axis-aligned bounding box.
double mean_bounding_box_perimeter(const Array2D<double>& pose, const std::vector<int>& joints);

// All metrics. `joints`: the subset (default_model_joints() in practice); `wrists`: the wrist
// joints (RWrist 3 and LWrist 6 by default).
BehaviourMetrics compute_behaviour_metrics(const Array2D<double>& pose, const std::vector<int>& joints,
                                           const std::vector<int>& wrists = {3, 6}, double fps = 15.0);

// Dist.(X, Target) of the paper: |metric(X) - metric(Target)| per metric.
BehaviourMetrics metric_distance(const BehaviourMetrics& x, const BehaviourMetrics& target);

}  // namespace zsm
