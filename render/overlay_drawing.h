#pragma once
// Drawing one rendered frame: the planned tracks' skeletons at given pose frames, the legend and the
// annotation strip (time, speaker, style, checkpoint), onto a yuv420p frame. Only the rectangles that
// receive drawing are converted to BGR and back (media/yuv420_image.h), so the rest of the frame is
// left exactly as decoded and the cost does not grow with the frame size.
#include <cstddef>
#include <vector>

#include "media/yuv420_image.h"
#include "render/overlay_plan.h"

namespace zsm {

// The output frame for a source frame: the source copied into every panel (one panel: the source
// itself, shared, not copied). `source` must have the plan's panel size.
Yuv420Image compose_panels(const Yuv420Image& source, const OverlayPlan& plan);

// Absolute joint positions of frame t of a track in panel pixels (NaN where missing).
void track_frame_points(const PlannedTrack& track, std::size_t t, std::array<double, kPatsSkeletonJoints>& x,
                        std::array<double, kPatsSkeletonJoints>& y);

// `pose_frames[i]`: the frame of plan.tracks[i] to draw, or -1 to draw none (outside the track).
// `seconds`: the time shown in the strip.
void draw_overlay(Yuv420Image& frame, const OverlayPlan& plan, const std::vector<std::ptrdiff_t>& pose_frames,
                  double seconds);

}  // namespace zsm
