#pragma once
// The baselines of the objective evaluation that need no model:
// - "source": the source speaker's own gestures on the interval (what the paper's
//   Dist.(Source, Target) measures; on L1/PCK, the content without any style transfer).
// - "target_mean_pose": the target speaker's mean pose (over all frames of its segments),
//   held still for the interval's length: the target's posture with no motion.
// - "nearest_neighbour": content retrieval in the target's own gestures. For each window of
//   window_frames frames of the source, the target segment whose content features are closest
//   (Euclidean, eval/content_features.h) gives its first frames (repeated from its start when it
//   is shorter than the window); the windows are laid end to end.
// Each throws Error when a case's target speaker has no segments.
// - "counterfactual": the pair's counterfactual ground truth itself (synthetic corpora), the
//   reference a perfect model would reproduce. Its L1 is 0 and its PCK 1 by construction; its
//   shares say how close to the target speaker's average behaviour one interval truly performed
//   in that style comes: a share claim the ground truth misses cannot be met by reproducing each
//   interval's truth, only by departing from it (towards the target's average behaviour). Role
//   `reference`. Throws Error when a case has no ground truth.
#include "eval/evaluation_inputs.h"

namespace zsm {

PoseSystem source_gestures_baseline();
PoseSystem target_mean_pose_baseline();
PoseSystem nearest_neighbour_baseline();
PoseSystem counterfactual_reference();
// The three, in that order.
std::vector<PoseSystem> default_baselines();

}  // namespace zsm
