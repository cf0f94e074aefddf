#pragma once
// Rendering pose tracks over a video (or a plain canvas) into an H.264 + AAC mp4, as a oneTBB flow
// graph:
//
//   render_source (input_node: nodes/render_frame_source; decodes the video as yuv420p, serial)
//     -> in_flight_limit (limiter_node: at most kRenderInFlightPerJob * jobs + 2 frames in the
//        graph, whatever the video's length; the encoder's completions decrement it)
//     -> render_draw (function_node, concurrency `jobs`: nodes/render_draw_node)
//     -> in_order (sequencer_node on the frame index)
//     -> render_encode (function_node, serial: nodes/render_encode_node, audio muxed in sync)
//
// Clocks: pose frame k covers [k / 15, (k + 1) / 15) s of pose time; pose time 0 falls
// `pose_start` seconds after the video's first frame. Every video frame whose pose time lies in
// [0, longest track's end) is rendered with its own timestamp (variable frame rates kept), showing
// each track's pose frame covering that time; the output starts at 0 with the first such frame, and
// its audio is the audio playing from that moment, cut at the last frame's end.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "render/overlay_plan.h"

namespace zsm {

struct RenderOptions {
  std::vector<std::string> poses;   // PATS-layout .h5 files, one track each
  std::vector<std::string> labels;  // legend labels (fewer than poses: the rest from the files)
  std::string video;                // draw over this video's frames; empty: a canvas
  cv::Size canvas{0, 0};            // canvas (panel) size when there is no video; 0x0 = 1280x720
  double canvas_fps = 15;           // canvas frame rate
  std::string audio;                // audio file for the output (its time 0 = pose time 0); empty:
                                    // the video's own audio, or none
  RenderLayout layout = RenderLayout::kOverlay;
  bool fingers = false;
  bool blind = false;               // render/overlay_plan.h OverlayPlanOptions::blind
  // Canvas mapping: box (fit the tracks' bounding box) or identity; over a video always identity.
  PoseFit canvas_fit = PoseFit::kBox;
  double pose_start = 0;            // seconds after the video's first frame where pose time 0 falls
  std::string out;                  // .mp4 written (to <out>.tmp, renamed when complete)
  int crf = 23;
  std::string preset = "veryfast";
  int audio_bitrate = 128000;
  std::size_t jobs = 0;             // drawing concurrency (and TBB threads); 0 = all cores
  bool progress = true;
};

inline constexpr std::size_t kRenderInFlightPerJob = 2;

struct RenderTrackReport {
  std::string path, label, pose_key, speaker, style_spec, checkpoint_hash;
  std::size_t frames = 0;  // pose frames in the file
  std::vector<int> joints;  // joints drawn
};

struct RenderReport {
  std::string out;
  std::size_t frames = 0;         // video frames written
  int width = 0, height = 0;
  double video_seconds = 0, audio_seconds = 0, audio_silence_seconds = 0;
  std::string audio_source;       // the audio file muxed, or "" for a silent video
  double source_start = 0;        // the first rendered frame, seconds after the video's first frame
  std::vector<RenderTrackReport> tracks;
  std::vector<std::string> notes; // what the user should know: overlaps cut, silence, ...
  double seconds = 0;             // wall time of the render
};

// Throws InputError naming the file when a pose file, the video or the audio cannot be read, or
// when the poses and the video do not overlap; zsm::Error when the output cannot be written. No
// file is left at `out` (nor <out>.tmp) unless the render completed.
RenderReport run_render(const RenderOptions& options);

nlohmann::json render_report_json(const RenderReport& report);

}  // namespace zsm
