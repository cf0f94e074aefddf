// zsm-pipeline render --poses FILE.h5 [--poses FILE2.h5 ...] [--label NAME ...] [--video SRC | --canvas WxH]
//                     [--audio SRC] [--layout overlay|side-by-side] [--fingers] --out OUT.mp4 [--json]
// Draws PATS skeletons over a video's frames (aligned by timestamp) or on a plain canvas and writes a
// browser-playable H.264 + AAC mp4 (pipeline/render_graph.h).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "cli/file_name_validators.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/removal_on_interrupt.h"
#include "media/video_encoder.h"
#include "pipeline/render_graph.h"

namespace zsm::cli {
namespace {

struct RenderArgs {
  RenderOptions options;
  std::string canvas_text;
  std::string layout_text = "overlay";
  std::string fit_text = "box";
  bool json = false;
};

// "WxH" -> size; throws std::invalid_argument.
cv::Size parse_size(const std::string& text) {
  const auto x = text.find_first_of("xX");
  std::size_t a = 0, b = 0;
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
  } catch (const std::exception&) {
    throw std::invalid_argument("--canvas '" + text + "': expected WIDTHxHEIGHT, e.g. 1280x720");
  }
  if (a != x || b != text.size() - x - 1 || w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 || h % 2)
    throw std::invalid_argument("--canvas '" + text + "': width and height must be even numbers from 16 to 8192");
  return {w, h};
}

void run(RenderArgs& args, int& exit_status) {
  try {
    RenderOptions& o = args.options;
    if (!args.canvas_text.empty()) o.canvas = parse_size(args.canvas_text);
    if (o.labels.size() > o.poses.size())
      throw std::invalid_argument("more --label (" + std::to_string(o.labels.size()) + ") than --poses (" +
                                  std::to_string(o.poses.size()) + ")");
    for (const auto& p : o.poses) {
      std::error_code ec;
      if (std::filesystem::is_directory(p, ec))
        throw std::invalid_argument("--poses " + p + " is a folder: give one .h5 file per track, --poses repeated (render draws "
                                    "one video; `zsm-pipeline study` renders the stimuli of many pairs)");
    }
    o.layout = args.layout_text == "side-by-side" ? RenderLayout::kSideBySide : RenderLayout::kOverlay;
    o.canvas_fit = args.fit_text == "identity" ? PoseFit::kIdentity : args.fit_text == "panel" ? PoseFit::kBoxPerPanel : PoseFit::kBox;
    o.progress = stderr_is_terminal();  // a bar on a terminal only, never in logs
    // A Ctrl-C or a kill mid-render leaves no OUT.tmp (the encoder's partial file) behind.
    const RemovalOnInterrupt partial_output(Mp4Writer::partial_path(o.out));
    const RenderReport report = run_render(o);
    if (args.json) {
      nlohmann::json j = render_report_json(report);
      j["ok"] = true;  // a failure throws: {"ok": false, "error": ...} below
      std::cout << json_text(j) << std::endl;
    }
    else std::cout << report.out << std::endl;  // the path written
    exit_status = kExitOk;
  } catch (const std::invalid_argument& e) {
    log_error("render: " + std::string(e.what()));
    if (args.json) std::cout << json_text(nlohmann::json{{"ok", false}, {"error", e.what()}}) << std::endl;
    exit_status = kExitUsage;
  } catch (const Error& e) {
    log_error("render: " + std::string(e.what()));
    if (args.json) std::cout << json_text(nlohmann::json{{"ok", false}, {"error", e.what()}}) << std::endl;
    exit_status = kExitFailures;
  }
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<RenderArgs>();
  RenderOptions& o = args->options;
  auto* cmd = app.add_subcommand(
      "render",
      "Draw PATS pose tracks (catalog intervals, raw-ingest output, synthesized files) over a video or on a plain "
      "canvas, into an H.264 + AAC mp4 that browsers play");
  cmd->add_option("--poses", o.poses,
                  "PATS-layout .h5 file (pose/data, else pose/normalize); repeat for several tracks, each in its own "
                  "colour")
      ->required();  // a missing or unreadable file is reported by the render, naming it (exit 1)
  cmd->add_option("--label", o.labels, "Legend label of each --poses track, in order (default: the file's speaker, "
                                       "else its name)");
  auto* video = cmd->add_option("--video", o.video,
                                "Draw over this video's frames (any FFmpeg input; pose pixels are the video's pixels, "
                                "each frame shows the pose frame covering its timestamp, variable frame rates kept)");
  auto* canvas = cmd->add_option("--canvas", args->canvas_text,
                                 "Draw on a plain WIDTHxHEIGHT canvas instead of a video (default when no --video: "
                                 "1280x720); the size of each panel: side-by-side, N tracks make a video N canvases wide");
  video->excludes(canvas);
  cmd->add_option("--audio", o.audio,
                  "Audio for the output (any FFmpeg input; its time 0 is pose time 0). Default: the video's own audio; "
                  "none on a canvas");
  cmd->add_option("--layout", args->layout_text,
                  "overlay: every track on one picture; side-by-side: each track in its own panel")
      ->check(CLI::IsMember({"overlay", "side-by-side"}))
      ->capture_default_str();
  cmd->add_flag("--fingers", o.fingers, "Also draw the finger joints, where a track has them");
  // The canvas options mean nothing over a video, nor --pose-start without one: refused, not ignored.
  cmd->add_option("--fit", args->fit_text,
                  "Canvas only: box fits the tracks' bounding box (all frames) into the canvas with a margin, one scale "
                  "for every panel; panel fits each side-by-side panel to its own tracks (tracks of different recordings); "
                  "identity draws pose pixels as canvas pixels (a canvas of the source video's size)")
      ->check(CLI::IsMember({"box", "panel", "identity"}))
      ->capture_default_str()
      ->excludes(video);
  cmd->add_option("--fps", o.canvas_fps, "Canvas only: frame rate (15 = one frame per pose frame)")
      ->check(CLI::Range(1.0, 120.0))
      ->capture_default_str()
      ->excludes(video);
  cmd->add_option("--pose-start", o.pose_start,
                  "Video only: seconds after the video's first frame where pose frame 0 begins (0 for raw-ingest "
                  "output of the same video)")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str()
      ->needs(video);
  cmd->add_option("-o,--out", o.out, "Output .mp4 (written to OUT.tmp, renamed when complete)")
      ->required()
      ->check(extension_in({".mp4", ".m4v", ".mov"}, "render writes MP4 (H.264 + AAC): name it .mp4"));
  cmd->add_option("--crf", o.crf, "x264 constant rate factor (lower = better)")->check(CLI::Range(0, 51))->capture_default_str();
  cmd->add_option("--preset", o.preset, "x264 preset")
      ->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower"}))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", o.jobs, "Frames drawn in parallel (and TBB threads); 0 = all cores")->capture_default_str()->check(thread_count(true));
  cmd->add_flag("--json", args->json, "Print one JSON object (frames, durations, tracks, notes) on stdout");
  cmd->callback([args, &exit_status] { run(*args, exit_status); });
}

}  // namespace zsm::cli
