// Raw ingest speed: OpenPose JSON parsing, the pose kernels (tracking, mapping, gap filling, 15 fps
// resampling, PATS conventions) on a long synthetic track, and the whole graph on the signer fixture.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/log.h"
#include "media/video_frame_times.h"
#include "pipeline/raw_ingest_graph.h"
#include "pose/main_speaker_tracking.h"
#include "pose/openpose_to_pats.h"
#include "pose/pose_gap_filling.h"
#include "pose/pose_resampling.h"
#include "storage/openpose_json.h"

namespace {

namespace fs = std::filesystem;

std::string fixture_json() {
  std::ifstream in(std::string(ZSM_FIXTURES_DIR) + "/openpose/video_000000000000_keypoints.json");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_ParseOpenPoseFrame(benchmark::State& state) {
  const std::string text = fixture_json();
  for (auto _ : state) benchmark::DoNotOptimize(zsm::parse_openpose_frame(text, "bench.json"));
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseOpenPoseFrame);

// `frames` frames at 30 fps with a speaker and a bystander, the speaker lost 1 frame in 50.
std::vector<zsm::OpenPoseFrame> synthetic_track(std::size_t frames) {
  const zsm::OpenPoseFrame base = zsm::parse_openpose_frame(fixture_json(), "bench.json");
  zsm::OpenPosePerson bystander = base.people[0];
  for (std::size_t k = 0; k + 2 < bystander.body.size(); k += 3) bystander.body[k] *= 0.3f;
  std::mt19937 rng(7);
  std::normal_distribution<float> jitter(0.0f, 2.0f);
  std::vector<zsm::OpenPoseFrame> out(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    zsm::OpenPosePerson p = base.people[0];
    for (auto* part : {&p.body, &p.hand_left, &p.hand_right})
      for (std::size_t k = 0; k + 2 < part->size(); k += 3)
        if ((*part)[k + 2] > 0) (*part)[k] += jitter(rng);
    out[i].people.push_back(bystander);
    if (i % 50 != 25) out[i].people.push_back(p);
  }
  return out;
}

void BM_PoseKernels(benchmark::State& state) {
  const auto frames = synthetic_track(static_cast<std::size_t>(state.range(0)));
  std::vector<double> times(frames.size());
  for (std::size_t i = 0; i < times.size(); ++i) times[i] = static_cast<double>(i) / 30.0;
  zsm::SpeakerTrackingOptions o;
  o.image_width = 1280;
  o.image_height = 720;
  for (auto _ : state) {
    const auto chosen = zsm::track_main_speaker(frames, o);
    auto seq = zsm::map_openpose_track(frames, chosen, times);
    zsm::fill_pose_gaps(seq);
    benchmark::DoNotOptimize(zsm::pose_sequence_to_pats(zsm::resample_pose_sequence(seq, 15.0)));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));  // source frames
}
BENCHMARK(BM_PoseKernels)->Arg(9000)->Unit(benchmark::kMillisecond);

void BM_RawIngestSignerFixture(benchmark::State& state) {
  zsm::set_log_level(zsm::LogLevel::kQuiet);
  const fs::path tmp = fs::temp_directory_path() / ("zsm_raw_bench_" + std::to_string(std::random_device{}()));
  const fs::path dir = tmp / "raw" / "signer";
  const std::size_t videos = static_cast<std::size_t>(state.range(0));
  for (std::size_t v = 0; v < videos; ++v) {
    const std::string stem = "clip" + std::to_string(v);
    fs::create_directories(dir / (stem + "_openpose"));
    fs::copy_file(std::string(ZSM_FIXTURES_DIR) + "/video/signer-720p-9f.mp4", dir / (stem + ".mp4"));
    for (int i = 0; i < 9; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "_%012d_keypoints.json", i);
      fs::copy_file(std::string(ZSM_FIXTURES_DIR) + "/openpose/video_000000000000_keypoints.json",
                    dir / (stem + "_openpose") / (stem + name));
    }
  }
  zsm::RawIngestOptions options;
  options.raw_root = (tmp / "raw").string();
  options.pats_out = (tmp / "pats").string();
  options.jobs = 2;
  options.progress = false;
  for (auto _ : state) benchmark::DoNotOptimize(zsm::run_raw_ingest(options));
  state.SetItemsProcessed(state.iterations() * state.range(0));  // videos
  fs::remove_all(tmp);
}
BENCHMARK(BM_RawIngestSignerFixture)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();

// A minute of 1280x720 30 fps H.264 (B-frames) + AAC made by the ffmpeg CLI, with 1800 OpenPose
// JSON files (the fixture's frames in turn): raw ingest of it beside `ffmpeg -i V -f null -`, the
// time it takes only to decode it. Raw ingest decodes the audio and demuxes the video (no pixel:
// the poses come from the JSON), so it should take well under ffmpeg's decode.
// A folder removed when the program ends (the benchmark's generated inputs).
struct ScratchDir {
  fs::path path;
  ~ScratchDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

const fs::path& minute_of_hd_video() {
  static const ScratchDir root{[] {
    const fs::path tmp = fs::temp_directory_path() / ("zsm_raw_bench_hd_" + std::to_string(std::random_device{}()));
    const fs::path dir = tmp / "raw" / "speaker";
    fs::create_directories(dir / "clip_openpose");
    const std::string video = (dir / "clip.mp4").string();
    const std::string make = "ffmpeg -v error -y -f lavfi -i testsrc2=size=1280x720:rate=30 -f lavfi -i "
                             "sine=frequency=220:sample_rate=44100 -t 60 -c:v libx264 -preset veryfast -bf 2 -c:a aac "
                             "-pix_fmt yuv420p '" + video + "'";
    if (std::system(make.c_str()) != 0) std::fprintf(stderr, "could not make %s with the ffmpeg CLI\n", video.c_str());
    for (int i = 0; i < 1800; ++i) {
      char src[96], name[64];
      std::snprintf(src, sizeof src, "/openpose/video_%012d_keypoints.json", i % 9);
      std::snprintf(name, sizeof name, "clip_%012d_keypoints.json", i);
      fs::copy_file(std::string(ZSM_FIXTURES_DIR) + src, dir / "clip_openpose" / name);
    }
    return tmp;
  }()};
  return root.path;
}

void BM_RawIngestMinuteOfHdVideo(benchmark::State& state) {
  zsm::set_log_level(zsm::LogLevel::kQuiet);
  const fs::path& tmp = minute_of_hd_video();
  zsm::RawIngestOptions options;
  options.raw_root = (tmp / "raw").string();
  options.pats_out = (tmp / "pats").string();
  options.jobs = 1;
  options.progress = false;
  for (auto _ : state) {
    fs::remove_all(tmp / "pats");
    benchmark::DoNotOptimize(zsm::run_raw_ingest(options));
  }
  state.counters["video_s"] = 60;
}
BENCHMARK(BM_RawIngestMinuteOfHdVideo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The pose clock's own pass over the same video (the demuxer's packets, no pixel): what raw ingest
// would save by taking the frame times from the audio pass's demux instead of opening the video a
// second time.
void BM_VideoClockOfTheSameVideo(benchmark::State& state) {
  const std::string video = (minute_of_hd_video() / "raw/speaker/clip.mp4").string();
  for (auto _ : state) benchmark::DoNotOptimize(zsm::read_video_clock(video));
  state.counters["video_s"] = 60;
}
BENCHMARK(BM_VideoClockOfTheSameVideo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

void BM_FfmpegDecodeOfTheSameVideo(benchmark::State& state) {
  const std::string command = "ffmpeg -v error -i '" + (minute_of_hd_video() / "raw/speaker/clip.mp4").string() + "' -f null -";
  for (auto _ : state)
    if (std::system(command.c_str()) != 0) state.SkipWithError("ffmpeg failed");
  state.counters["video_s"] = 60;
}
BENCHMARK(BM_FfmpegDecodeOfTheSameVideo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
