#pragma once
// A generated pose (the model's joint subset) completed to the 52 PATS joints of pose/normalize.
// The model predicts `joints` (x of each, then y, in pose/normalize units relative to the neck);
// the other joints get a fixed rest value:
//   - joint 0 (the neck: pose/normalize keeps its absolute pixel position) is `neck` of each frame
//     (in synthesis: the source interval's own neck, so the output stays where the source speaker was);
//   - every other joint hangs at its rest offset from its nearest generated ancestor in the
//     skeleton (kPatsParents): with the default subset the fingers follow their generated hand root
//     (10, 31) rigidly in the rest hand shape; a joint without a generated ancestor stays at its
//     rest position (relative to the neck).
// The rest pose is one pose/normalize frame; synthesis uses the source interval's per-joint mean
// (mean_pose_frame), so the hands keep a plausible shape for that body.
#include <vector>

#include "core/array2d.h"

namespace zsm {

// Per-column mean over the frames of a (T, C) pose (zeros when T = 0).
std::vector<double> mean_pose_frame(const Array2D<double>& pose);

// (T, 104) pose/normalize from the generated (T, 2 * joints.size()) pose, `rest` (104 values) and
// `neck` (a (>= T, 104) array whose joint-0 columns give each frame's neck). Throws zsm::Error
// when the shapes do not fit or a joint index is not a PATS joint.
Array2D<double> complete_generated_pose(const Array2D<float>& generated, const std::vector<int>& joints,
                                        const std::vector<double>& rest, const Array2D<double>& neck);

}  // namespace zsm
