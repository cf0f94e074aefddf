#pragma once
// A main speaker's 52 PATS joints over time, in absolute image pixels, before the PATS
// conventions (neck-relative coordinates, 15 fps) are applied.
#include <cstdint>
#include <vector>

#include "core/array2d.h"

namespace zsm {

struct PoseSequence {
  Array2D<double> xy;          // (N, 104): columns 0..51 x, 52..103 y, absolute pixels
  Array2D<double> confidence;  // (N, 104): the joint's confidence, repeated for x and y; 0 = not detected
  // (N, 52): 1 where the joint's position is known, detected or filled by interpolation (a filled
  // joint keeps confidence 0). Positions of unknown joints are meaningless.
  Array2D<std::uint8_t> known;
  std::vector<double> times;  // (N) seconds, increasing

  std::size_t frames() const { return xy.rows; }
};

// An empty sequence of n frames: everything unknown, times left 0.
PoseSequence make_pose_sequence(std::size_t frames);

// The three PATS pose arrays, each (T, 104).
struct PatsPoseArrays {
  Array2D<double> data;        // pose/data: joint 0 = absolute neck, the others relative to it
  Array2D<double> normalize;   // pose/normalize: pose/data scaled to a shoulder width of 167
  Array2D<double> confidence;  // pose/confidence
};

// PATS conventions on a sequence already at 15 fps. Joints whose position is unknown are put on the
// neck (relative 0) with confidence 0; a frame whose neck is unknown is all zeros.
PatsPoseArrays pose_sequence_to_pats(const PoseSequence& sequence);

}  // namespace zsm
