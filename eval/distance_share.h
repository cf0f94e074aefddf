#pragma once
// The paper's distances to the target style and "share of the total distance" (sections 3.3 and
// 4.1), for one behaviour-dynamics metric m over the N (source, target) pairs of a group:
//   Dist_avg(X, Target) = (1 / N) sum_i | m(X_i) - m(Target_i) |
// where X_i are the gestures of system X for pair i (X = Source: the source speaker's own
// gestures on that interval) and m(Target_i) is the metric of pair i's target speaker's own
// gestures. The figures report the two distances as parts of their sum ("Dist.(Source, Target)
// is higher than 70 % of the total distance ... thus Dist.(ZS-MSTM, Target) is less than 30 %"):
//   share(X) = Dist_avg(X, Target) / (Dist_avg(Source, Target) + Dist_avg(X, Target)),
// a ratio of the averaged distances (not an average of per-pair ratios); the source's share is
// 1 - share(X). Undefined (NaN) when both distances are 0.
#include <vector>

#include "eval/bootstrap.h"

namespace zsm {

double distance_share(double distance, double source_distance);

struct DistanceShare {
  Estimate source_distance;  // Dist_avg(Source, Target)
  Estimate distance;         // Dist_avg(X, Target)
  Estimate share;            // share(X), with its interval from the same resamples of pairs
};

// x[i], source[i], target[i]: the metric of system X's, the source's and the target speaker's
// gestures for pair i (equal lengths, else Error). `resamples` must be over x.size() items.
DistanceShare distance_share(const std::vector<double>& x, const std::vector<double>& source,
                             const std::vector<double>& target, const BootstrapResamples& resamples);

}  // namespace zsm
