#pragma once
// Resampling a pose sequence to a fixed frame rate by timestamps (variable source frame rates and
// dropped frames are handled because only the times matter). Output frame t is at time
// times[0] + t / fps, for every such time up to the last source frame's time, and takes the
// linear interpolation of the two source frames around it (a source frame at exactly that time
// is taken as is).
//  - A joint is known in the output when it is known in both source frames (or in the one exact
//    frame); otherwise it is unknown.
//  - Confidence is interpolated likewise when both sources detected the joint (confidence > 0),
//    else 0: an interpolated value is only as trustworthy as its weaker end.
#include "pose/pose_sequence.h"

namespace zsm {

// Output frame count for a sequence spanning `span_seconds` from its first to its last frame.
std::size_t resampled_frame_count(double span_seconds, double fps);

PoseSequence resample_pose_sequence(const PoseSequence& source, double fps);

}  // namespace zsm
