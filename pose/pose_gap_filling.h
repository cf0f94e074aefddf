#pragma once
// Short gaps in detection, filled by linear interpolation in time: a joint whose position is
// unknown over a run of frames gets, when the run is bounded on both sides by frames where the
// joint is known and lasts at most `max_gap_seconds` (from the last known frame before it to the
// first after it), positions interpolated between those two frames. Filled joints become known
// but keep confidence 0, so a reader can tell them from detections.
#include <cstddef>

#include "pose/pose_sequence.h"

namespace zsm {

struct GapFillOptions {
  double max_gap_seconds = 0.5;
};

struct GapFillReport {
  // Frames where the speaker was missing altogether (no joint known) and whose neck was filled.
  std::size_t frames_filled = 0;
  // Joint positions filled, over all frames (includes those of frames_filled).
  std::size_t joints_filled = 0;
};

GapFillReport fill_pose_gaps(PoseSequence& sequence, const GapFillOptions& options = {});

}  // namespace zsm
