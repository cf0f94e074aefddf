// render speed: one overlay track drawn over a 1280x720 30 fps H.264 + AAC source (made here with
// the ffmpeg CLI: testsrc2 and a mono tone), against the ffmpeg CLI decoding and re-encoding the same
// video with the same encoder settings (libx264 veryfast crf 23 yuv420p, AAC 128 kb/s mono,
// faststart). Plain main that prints a table; best of --runs for each.
//   render_bench [--seconds 20] [--runs 3] [--jobs 0]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/log.h"
#include "pipeline/render_graph.h"
#include "pose/pats_skeleton.h"
#include "storage/pats_h5.h"
#include "core/pats_interval.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  if (status != 0) std::fprintf(stderr, "render_bench: failed (%d): %s\n", status, command.c_str());
  return status;
}

// A speaker at the middle of a 1280x720 picture swinging the right forearm, `frames` at 15 fps.
void write_pose(const std::string& path, std::size_t frames) {
  zsm::PatsInterval iv;
  iv.pose_data = zsm::Array2D<double>(frames, zsm::kPatsPoseColumns, 0.0);
  auto& p = *iv.pose_data;
  for (std::size_t t = 0; t < frames; ++t) {
    const double a = std::sin(static_cast<double>(t) / 15.0 * 3.0);
    auto set = [&](int j, double x, double y) {
      p.at(t, zsm::pats_x_column(j)) = x;
      p.at(t, zsm::pats_y_column(j)) = y;
    };
    set(0, 640, 300);  // neck, absolute
    set(zsm::pats_joint::kRShoulder, -90, 10);
    set(zsm::pats_joint::kRElbow, -110, 130);
    set(zsm::pats_joint::kRWrist, -60 + 60 * a, 220 - 40 * a);
    set(zsm::pats_joint::kLShoulder, 90, 10);
    set(zsm::pats_joint::kLElbow, 110, 130);
    set(zsm::pats_joint::kLWrist, 60, 230);
    set(zsm::pats_joint::kNose, 0, -90);
    set(zsm::pats_joint::kREye, -20, -110);
    set(zsm::pats_joint::kLEye, 20, -110);
  }
  iv.attributes["source_speaker"] = "bench";
  zsm::write_pats_interval(path, iv);
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 20, runs = 3;
  std::size_t jobs = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds") seconds = std::atoi(argv[i + 1]);
    else if (a == "--runs") runs = std::atoi(argv[i + 1]);
    else if (a == "--jobs") jobs = static_cast<std::size_t>(std::atoi(argv[i + 1]));
  }
  zsm::set_log_level(zsm::LogLevel::kQuiet);
  const fs::path dir = fs::temp_directory_path() / ("zsm_render_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string src = (dir / "src.mp4").string(), pose = (dir / "pose.h5").string();
  const std::string encoder = "-c:v libx264 -preset veryfast -crf 23 -pix_fmt yuv420p -c:a aac -b:a 128k -ac 1 "
                              "-movflags +faststart";
  if (shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=1280x720:rate=30 -f lavfi -i sine=frequency=220:sample_rate=48000 "
            "-t " + std::to_string(seconds) + " " + encoder + " " + src) != 0)
    return 1;
  write_pose(pose, static_cast<std::size_t>(seconds) * 15);

  double render_best = 1e9, ffmpeg_best = 1e9;
  std::size_t frames = 0;
  for (int r = 0; r < runs; ++r) {
    zsm::RenderOptions o;
    o.poses = {pose};
    o.video = src;
    o.out = (dir / "render.mp4").string();
    o.progress = false;
    o.jobs = jobs;
    const auto t0 = Clock::now();
    const zsm::RenderReport report = zsm::run_render(o);
    render_best = std::min(render_best, seconds_since(t0));
    frames = report.frames;

    const auto t1 = Clock::now();
    if (shell("ffmpeg -v error -y -i " + src + " " + encoder + " " + (dir / "ffmpeg.mp4").string()) != 0) return 1;
    ffmpeg_best = std::min(ffmpeg_best, seconds_since(t1));
  }
  fs::remove_all(dir);

  std::printf("render_bench: 1280x720 30 fps source, %d s (%zu frames), one overlay track, best of %d, jobs %zu\n",
              seconds, frames, runs, jobs);
  std::printf("%-34s %9s %14s\n", "job", "seconds", "x real time");
  std::printf("%-34s %9.2f %14.2f\n", "zsm-pipeline render (overlay)", render_best, seconds / render_best);
  std::printf("%-34s %9.2f %14.2f\n", "ffmpeg decode + re-encode", ffmpeg_best, seconds / ffmpeg_best);
  std::printf("render / ffmpeg time ratio: %.2f\n", render_best / ffmpeg_best);
  return 0;
}
