#include "pipeline/render_graph.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/output_over_input.h"
#include "core/pats_interval.h"
#include "core/text_case.h"
#include "media/audio_reader.h"
#include "media/frame_orientation.h"
#include "media/video_frame_times.h"
#include "nodes/render_draw_node.h"
#include "nodes/render_encode_node.h"
#include "nodes/render_frame_source.h"
#include "pose/pats_skeleton.h"
#include "render/pose_extent.h"
#include "render/pose_track.h"

namespace zsm {
namespace {

constexpr long long kMaxEncodedWidth = 16384;  // libx264's largest frame width

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", s);
  return b;
}

// AAC's sample rates; anything else is resampled to 48 kHz.
bool aac_rate(int r) {
  for (int a : {96000, 88200, 64000, 48000, 44100, 32000, 24000, 22050, 16000, 12000, 11025, 8000})
    if (a == r) return true;
  return false;
}

std::unique_ptr<AudioReader> open_audio(const std::string& path) {
  auto reader = std::make_unique<AudioReader>(path);
  if (!aac_rate(reader->sample_rate())) reader = std::make_unique<AudioReader>(path, 48000);
  return reader;
}

}  // namespace

RenderReport run_render(const RenderOptions& o) {
  namespace flow = tbb::flow;
  const auto start = std::chrono::steady_clock::now();
  if (o.poses.empty()) throw Error("render: no pose file given");
  if (o.out.empty()) throw Error("render: no output file given");
  if (std::error_code ec; std::filesystem::is_directory(o.out, ec))  // said before the frames are drawn, not after
    throw InputError(o.out, "is a folder: give the output .mp4 file's name");
  for (const auto& poses : o.poses) refuse_output_over_inputs(o.out, {{"pose file", poses}});
  refuse_output_over_inputs(o.out, {{"video", o.video}, {"audio", o.audio}});
  const std::size_t jobs = o.jobs ? o.jobs : static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));
  RenderReport report;
  report.out = o.out;

  std::vector<PoseTrack> tracks;
  double pose_end = 0;
  for (std::size_t i = 0; i < o.poses.size(); ++i) {
    tracks.push_back(load_pose_track(o.poses[i], i < o.labels.size() ? o.labels[i] : ""));
    pose_end = std::max(pose_end, tracks.back().seconds());
  }
  for (const auto& t : tracks) {
    // Frames with nothing to draw: every joint the track would draw is missing (not finite).
    const std::vector<int> joints = track_joints(t, o.fingers);
    std::size_t empty = 0, non_finite = 0;  // non_finite: NaN or infinite positions in frames that are drawn
    for (std::size_t f = 0; f < t.frames(); ++f) {
      const bool nothing = std::none_of(joints.begin(), joints.end(), [&](int j) {
        return std::isfinite(t.absolute.at(f, pats_x_column(j))) && std::isfinite(t.absolute.at(f, pats_y_column(j)));
      });
      empty += nothing;
      if (!nothing && f < t.non_finite_positions.size()) non_finite += t.non_finite_positions[f];
    }
    if (empty == t.frames())
      report.notes.push_back(t.path + " has no joint position in any of its " + std::to_string(t.frames()) + " frames (" + t.pose_key +
                             " is NaN, infinite or all at the neck): nothing is drawn for it");
    else if (empty > 0)
      report.notes.push_back(t.path + ": " + std::to_string(empty) + " of its " + std::to_string(t.frames()) + " frames have no joint " +
                             "position (" + t.pose_key + " is NaN, infinite or all at the neck there): nothing is drawn for it in those");
    if (non_finite > 0)
      report.notes.push_back(t.path + ": " + counted(non_finite, "joint position") + " of " + t.pose_key + (non_finite == 1 ? " is" : " are") +
                             " NaN or infinite in frames that are drawn: those joints are left out there");
  }
  for (const auto& t : tracks)
    if (t.seconds() < pose_end - 1e-9)
      report.notes.push_back("track " + t.label + " (" + t.path + ") ends at " + seconds_text(t.seconds()) +
                             ", before the longest track (" + seconds_text(pose_end) + "): not drawn after its end");

  // The frames to render, from the video's packet times (no decoding): for the progress bar and to
  // say what of the poses and the video overlaps.
  std::size_t expected_frames = 0;
  if (!o.video.empty()) {
    const VideoClock video_clock = read_video_clock(o.video);
    const std::vector<double>& times = video_clock.frame_times;
    if (times.empty()) throw InputError(o.video, "has no video frame");
    double first_in = -1;
    for (double t : times) {
      const double pt = (t - times.front()) - o.pose_start;
      if (pt >= -1e-9 && pt < pose_end) {
        ++expected_frames;
        if (first_in < 0) first_in = pt;
      }
    }
    const double video_span = times.back() - times.front();
    if (expected_frames == 0)
      throw InputError(o.video, "has no frame inside the poses' span (pose time 0 at " + seconds_text(o.pose_start) +
                                    " of the video, poses " + seconds_text(pose_end) + " long, video " +
                                    seconds_text(video_span) + "): nothing to render; check --pose-start");
    report.source_start = first_in + o.pose_start;
    if (o.pose_start > 1e-9)
      report.notes.push_back("the video's first " + seconds_text(o.pose_start) + " (before pose time 0) are not rendered");
    // A frame's span: the mean spacing, or for a one-frame video its nominal rate's.
    const double frame_seconds = times.size() > 1          ? video_span / static_cast<double>(times.size() - 1)
                                 : video_clock.nominal_fps > 0 ? 1.0 / video_clock.nominal_fps
                                                               : 0.0;
    const double video_end = video_span + frame_seconds - o.pose_start;  // on the poses' clock
    if (video_span - o.pose_start > pose_end + 1e-6)
      report.notes.push_back("the video (" + seconds_text(video_span + frame_seconds) + ") runs past the poses' end (" +
                             seconds_text(pose_end + o.pose_start) + "): rendered the overlap only");
    if (video_end < pose_end - 1.0 / kPatsFps)
      report.notes.push_back("the poses (" + seconds_text(pose_end) + ") run past the video's end (" +
                             seconds_text(video_end) + " of pose time): rendered the overlap only, " +
                             std::to_string(expected_frames) + (expected_frames == 1 ? " frame" : " frames"));
  } else {
    expected_frames = static_cast<std::size_t>(std::ceil(pose_end * o.canvas_fps - 1e-9));
  }

  // Audio: the file given, else the video's own track, else none.
  std::unique_ptr<AudioReader> audio;
  RenderAudioClock clock = RenderAudioClock::kPoseClock;
  double pose_time_origin = 0;
  if (!o.audio.empty()) {
    audio = open_audio(o.audio);
    report.audio_source = o.audio;
    // A recording with its video (the raw ingest's source, say), under poses on a canvas: the
    // poses start at its first video frame, as the raw ingest aligns their speech, not at the
    // container's start. One frame at most is cover art, no video. (Over a --video, pose time is
    // that video's, from --pose-start, and the audio file's time 0 is pose time 0, as before.)
    if (o.video.empty()) {
      try {
        const std::vector<double> frames = video_frame_times(o.audio);
        if (frames.size() > 1) {
          pose_time_origin = frames.front();
          if (std::abs(pose_time_origin - audio->start_seconds()) > 0.01)
            report.notes.push_back(o.audio + " has a video stream, whose first frame is at " + seconds_text(pose_time_origin) +
                                   " and its audio at " + seconds_text(audio->start_seconds()) +
                                   ": pose time 0 is that first frame (where the raw ingest starts a video's poses and speech)");
        }
      } catch (const InputError&) {
        // no video stream (a speech file): its audio's time 0 is pose time 0
      }
    }
  } else if (!o.video.empty()) {
    try {
      audio = open_audio(o.video);
      clock = RenderAudioClock::kSourceContainer;
      report.audio_source = o.video;
    } catch (const MissingStreamError&) {
      report.notes.push_back(o.video + " has no audio stream: the output is silent (give --audio FILE to add one)");
    }
  } else {
    report.notes.push_back("no --audio given: the output is silent");
  }

  RenderSourceOptions so;
  so.video = o.video;
  so.canvas = o.canvas.area() > 0 ? o.canvas : cv::Size(1280, 720);
  so.canvas_fps = o.canvas_fps;
  so.pose_start = o.pose_start;
  so.pose_end = pose_end;
  RenderFrameSource source_body(so);
  const cv::Size drawn = source_body.frame_size();
  const std::optional<FrameOrientation> orientation = source_body.source_orientation();
  if (!orientation)
    report.notes.push_back(o.video + " has a display matrix that is no quarter turn or mirror (a rotation of about " +
                           std::to_string(source_body.source_rotation()) +
                           " degrees): its frames are drawn as stored, unturned (players, and the ffmpeg CLI, may show it turned; poses "
                           "found on a turned picture will not line up)");
  else if (!orientation->identity())
    report.notes.push_back(o.video + " asks players to show it with " + describe(*orientation) +
                           ": its frames are turned so, as players show them, before the poses are drawn (pose coordinates are read on "
                           "the shown picture, " + std::to_string(drawn.width) + "x" + std::to_string(drawn.height) +
                           "), and the output is upright with nothing to apply");
  // An odd size loses the stored last column or row; turned, that edge may show first: the shown
  // picture then starts one column (x) or row (y) into the picture the poses were found on, and
  // the poses move with it.
  const cv::Size stored = source_body.source_size();
  cv::Point2d cropped_first{0, 0};
  if (orientation) {
    const bool width_edge_first = stored.width % 2 != 0 && (orientation->transpose ? orientation->flip_y : orientation->flip_x);
    const bool height_edge_first = stored.height % 2 != 0 && (orientation->transpose ? orientation->flip_x : orientation->flip_y);
    if (width_edge_first) (orientation->transpose ? cropped_first.y : cropped_first.x) = 1;  // stored columns show as rows when transposed
    if (height_edge_first) (orientation->transpose ? cropped_first.x : cropped_first.y) = 1;
  }
  const bool odd_edge_shows_first = cropped_first.x != 0 || cropped_first.y != 0;
  const bool both = cropped_first.x != 0 && cropped_first.y != 0;
  const std::string shown_edge = both ? "row and column" : cropped_first.y != 0 ? "row" : "column";
  const std::string shift = both ? "up and left" : cropped_first.y != 0 ? "up" : "left";
  if (const cv::Size in = stored; in.width % 2 != 0 || in.height % 2 != 0)
    report.notes.push_back(o.video + " is " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                           (orientation && !orientation->identity() ? " as stored" : "") +
                           ": H.264 in yuv420p needs an even size, so its last " +
                           (in.width % 2 != 0 && in.height % 2 != 0 ? "column and row are"
                            : in.width % 2 != 0                     ? "column is"
                                                                    : "row is") +
                           " cropped (output " + std::to_string(drawn.width) + "x" + std::to_string(drawn.height) + ")" +
                           (odd_edge_shows_first ? "; turned or mirrored, that stored edge is the shown picture's first " + shown_edge +
                                                       ", so the poses are drawn 1 px " + shift + " to stay on the picture they were found on"
                                                 : std::string()));

  OverlayPlanOptions po;
  po.layout = o.layout;
  po.panel = drawn;
  po.fit = o.video.empty() ? o.canvas_fit : PoseFit::kIdentity;
  po.fingers = o.fingers;
  po.blind = o.blind;
  // libx264 takes frames up to 16384 pixels wide: a side-by-side of many panels of a wide
  // picture is said before anything is decoded, not left to the encoder's "invalid width".
  const long long side_by_side_width = static_cast<long long>(drawn.width) * static_cast<long long>(tracks.size());
  if (o.layout == RenderLayout::kSideBySide && side_by_side_width > kMaxEncodedWidth)
    throw InputError(o.out, "a side-by-side of " + std::to_string(tracks.size()) + " panels " + std::to_string(drawn.width) +
                                " px wide is " + std::to_string(side_by_side_width) + " px wide; H.264 frames are at most " +
                                std::to_string(kMaxEncodedWidth) + " (fewer --poses, a smaller --canvas, or --layout overlay)");
  OverlayPlan plan = make_overlay_plan(tracks, po);
  for (auto& t : plan.tracks) t.style.offset -= cropped_first;
  if (plan.box_outliers > 0)
    report.notes.push_back(std::to_string(plan.box_outliers) + " joint position" + (plan.box_outliers == 1 ? " lies" : "s lie") +
                           " more than three figure sizes from the rest, or beyond 1e6 px (no pose: a wild value in the file): left out "
                           "of the canvas fit, drawn off the panel (beyond 1e6 px, not drawn)");
  // Pose pixels are the video's pixels: poses found on a picture of another size miss the figure.
  // Counted on the head and shoulders, which a talking-head picture holds (hands and elbows may
  // leave it in a close-up).
  constexpr int kHeadAndShoulders[] = {pats_joint::kNeck, pats_joint::kRShoulder, pats_joint::kLShoulder,
                                       pats_joint::kNose, pats_joint::kREye, pats_joint::kLEye};
  if (!o.video.empty())
    for (const auto& t : tracks) {
      const PoseExtent e = pose_extent(t.absolute, drawn, kHeadAndShoulders);
      if (e.outside_share() >= 0.25) {
        char span[192];
        std::snprintf(span, sizeof span,
                      "%.0f%% of its head and shoulder positions lie outside the %dx%d picture (they span x %.0f..%.0f, y %.0f..%.0f)",
                      100 * e.outside_share(), drawn.width, drawn.height, e.min_x, e.max_x, e.min_y, e.max_y);
        report.notes.push_back(t.path + ": " + span + ": " + t.pose_key + " must be in this video's pixels; were the poses found on a picture "
                               "of another size?");
      }
    }
  for (const auto& t : plan.tracks) {
    RenderTrackReport r;
    r.path = t.track->path;
    r.label = t.track->label;
    r.pose_key = t.track->pose_key;
    r.speaker = t.track->speaker;
    r.style_spec = t.track->style_spec;
    r.checkpoint_hash = t.track->checkpoint_hash;
    r.frames = t.track->frames();
    r.joints = t.style.joints;
    report.tracks.push_back(std::move(r));
  }

  Mp4Settings ms;
  ms.width = plan.frame.width;
  ms.height = plan.frame.height;
  ms.fps = std::max(1, static_cast<int>(std::lround(source_body.nominal_fps())));
  ms.time_base = 90000;
  ms.crf = o.crf;
  ms.preset = o.preset;
  ms.threads = 0;
  ms.faststart = true;
  const VideoColourTags colour = source_body.colour_tags();
  ms.colour_space = colour.space;
  ms.colour_primaries = colour.primaries;
  ms.colour_transfer = colour.transfer;
  ms.audio_sample_rate = audio ? audio->sample_rate() : 0;
  ms.audio_bitrate = o.audio_bitrate;
  report.width = ms.width;
  report.height = ms.height;
  for (const auto& n : report.notes) log_warn("render: " + n);
  log_info("render: " + std::to_string(tracks.size()) + " track(s) over " +
           (o.video.empty() ? "a " + std::to_string(so.canvas.width) + "x" + std::to_string(so.canvas.height) + " canvas"
                            : o.video) +
           " -> " + o.out + " (" + std::to_string(ms.width) + "x" + std::to_string(ms.height) + ", " +
           counted(jobs, "job") + ")");

  const auto out_dir = std::filesystem::path(o.out).parent_path();
  std::error_code ec;
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir, ec);
  RenderEncodeNode encoder(o.out, ms, std::move(audio), clock, pose_time_origin);
  const RenderDrawNode draw_body(plan);
  std::unique_ptr<ProgressBar> progress;
  if (o.progress) progress = std::make_unique<ProgressBar>("render", expected_frames);
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs);
    flow::graph g;
    flow::input_node<RenderFrame> source(g, [&](tbb::flow_control& fc) -> RenderFrame {
      auto f = source_body.next();
      if (!f) {
        fc.stop();
        return {};
      }
      return std::move(*f);
    });
    flow::limiter_node<RenderFrame> in_flight(g, kRenderInFlightPerJob * jobs + 2);
    flow::function_node<RenderFrame, RenderFrame> draw(g, jobs, draw_body);
    flow::sequencer_node<RenderFrame> in_order(g, [](const RenderFrame& f) { return f.index; });
    flow::function_node<RenderFrame, flow::continue_msg> encode(g, flow::serial, [&](const RenderFrame& f) {
      encoder(f);
      if (progress) progress->advance();
      return flow::continue_msg{};
    });
    flow::make_edge(source, in_flight);
    flow::make_edge(in_flight, draw);
    flow::make_edge(draw, in_order);
    flow::make_edge(in_order, encode);
    flow::make_edge(encode, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  const RenderEncodeStats stats = encoder.finish();
  if (progress) progress->finish();
  report.frames = stats.frames;
  report.video_seconds = stats.video_seconds;
  report.audio_seconds = stats.audio_seconds;
  report.audio_silence_seconds = stats.audio_silence_seconds;
  if (stats.audio_silence_seconds > 0.05) {
    report.notes.push_back("the audio does not cover the whole video: " + seconds_text(stats.audio_silence_seconds) +
                           " of silence added");
    log_warn("render: " + report.notes.back());  // the notes before encoding were logged there
  }
  if (stats.audio_cut_seconds > 0.1) {  // less is the pose frames' rounding of the speech's end
    report.notes.push_back("the audio goes on past the video's end: " +
                           (stats.audio_cut_seconds >= RenderEncodeStats::kMaxCutCounted ? "at least " : std::string()) +
                           seconds_text(stats.audio_cut_seconds) + " of it cut");
    log_warn("render: " + report.notes.back());
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log_info("render: wrote " + o.out + ": " + std::to_string(report.frames) + (report.frames == 1 ? " frame, " : " frames, ") +
           seconds_text(report.video_seconds) + (report.audio_source.empty() ? ", silent" : ", with audio") + ", in " +
           seconds_text(report.seconds));
  return report;
}

nlohmann::json render_report_json(const RenderReport& r) {
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& t : r.tracks)
    tracks.push_back({{"path", t.path},
                      {"label", t.label},
                      {"pose_key", t.pose_key},
                      {"speaker", t.speaker},
                      {"style_spec", t.style_spec},
                      {"checkpoint_hash", t.checkpoint_hash},
                      {"frames", t.frames},
                      {"joints", t.joints}});
  return {{"out", r.out},
          {"frames", r.frames},
          {"width", r.width},
          {"height", r.height},
          {"video_seconds", r.video_seconds},
          {"audio_seconds", r.audio_seconds},
          {"audio_silence_seconds", r.audio_silence_seconds},
          {"audio_source", r.audio_source},
          {"source_start", r.source_start},
          {"tracks", tracks},
          {"notes", r.notes},
          {"seconds", r.seconds}};
}

}  // namespace zsm
