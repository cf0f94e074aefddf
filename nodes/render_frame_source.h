#pragma once
// The render graph's source: the frames of a video (decoded as yuv420p, in presentation order,
// variable frame rates kept: each frame keeps its own time and lasts until the next one; turned and
// mirrored as its display matrix asks, so that they are the picture players show), or blank canvas
// frames at a fixed rate; only those whose time falls inside the poses' span.
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "media/video_decoder.h"
#include "nodes/render_frame.h"

namespace zsm {

struct RenderSourceOptions {
  std::string video;                 // empty: a canvas
  cv::Size canvas{1280, 720};        // canvas size (even)
  cv::Scalar background{236, 236, 236};
  double canvas_fps = 15;
  // Where pose time 0 falls, in seconds of the video counted from its first frame.
  double pose_start = 0;
  // Frames are rendered while their pose time is in [0, pose_end): the longest track's end.
  double pose_end = std::numeric_limits<double>::infinity();
  int decoder_threads = 0;
};

// A frame's pose time -> the frame of a 15 fps pose track covering it (-1 before it, `frames` or
// more past it: the caller checks), tolerant of rounding (t = k / 15 gives k).
std::ptrdiff_t pose_frame_at(double pose_time);

class RenderFrameSource {
 public:
  // Opens the video (throws InputError naming it).
  explicit RenderFrameSource(const RenderSourceOptions& options);

  // The next frame to render; nullopt after the last. Throws InputError on a damaged video.
  std::optional<RenderFrame> next();

  // The frames' size: even (an odd-sized video loses its last stored column or row), and turned
  // with the picture (a quarter turn swaps width and height).
  cv::Size frame_size() const;
  cv::Size source_size() const;        // the video's own size as stored (the canvas without one)
  int source_rotation() const;         // VideoDecoder::rotation_degrees (0 without a video)
  // How the frames are turned (VideoDecoder::orientation; identity without a video); nullopt: the
  // display matrix is no quarter turn or mirror, and the frames are drawn as stored.
  std::optional<FrameOrientation> source_orientation() const;
  VideoColourTags colour_tags() const;
  double nominal_fps() const;

 private:
  bool decode(RenderFrame& out);       // the next decoded frame with its clocks, false at the end

  RenderSourceOptions options_;
  std::unique_ptr<VideoDecoder> decoder_;
  std::optional<RenderFrame> pending_;  // in the window, waiting for the next frame's time (its duration)
  std::optional<FrameOrientation> orientation_ = FrameOrientation{};  // how each decoded frame is turned
  bool started_ = false;
  bool done_ = false;
  double first_video_pts_ = 0;          // the video's first frame
  double first_rendered_pose_time_ = 0;
  bool have_first_rendered_ = false;
  double last_duration_ = 0;
  bool video_ended_ = false;  // the decoder gave its last frame (not stopped at the poses' end)
  std::size_t next_index_ = 0;
};

}  // namespace zsm
