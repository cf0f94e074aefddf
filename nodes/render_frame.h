#pragma once
// The message of the render graph (pipeline/render_graph.h): one frame from the source (a decoded
// video frame or a blank canvas) to the encoder, with its place on the output's, the source's and
// the poses' clocks.
#include <cstddef>

#include "media/yuv420_image.h"

namespace zsm {

struct RenderFrame {
  std::size_t index = 0;    // output order, from 0
  double pts = 0;           // output time, seconds: the first frame at 0
  double duration = 0;      // seconds this frame is shown
  double pose_time = 0;     // on the poses' clock: pose frame k covers [k / 15, (k + 1) / 15)
  double source_pts = 0;    // the source frame's time relative to its container's start (audio sync)
  Yuv420Image image;        // the source frame; after the draw node, the output frame
};

}  // namespace zsm
