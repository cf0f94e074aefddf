// Media speed figures (printed, not asserted):
//  1. log_mel_400 of one hour of 16 kHz audio on one core (target: at most 2 s), plus the Kaldi
//     fbank of the same hour; the hour is real speech (fixtures/audio/jfk.wav) tiled.
//  2. Decoding a video's frames vs `ffmpeg -i FILE -f null -` on the same file (target: within
//     1.2x), on a 30 s 1280x720 30 fps H.264 clip made with the ffmpeg CLI from testsrc in a
//     temporary folder. Our decoder is timed decode-only (as ffmpeg -f null does no pixel
//     conversion) and with the BGR conversion callers get.
// Usage: media_bench [--hours H] [--video-seconds S] [--repeats N]
#include <sched.h>
#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "media/audio_decoder.h"
#include "media/kaldi_fbank.h"
#include "media/pats_features.h"
#include "media/video_decoder.h"
#include "media/video_frame_times.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <typename F>
std::vector<double> time_runs(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t;
}

void print_runs(const char* what, const std::vector<double>& t) {
  std::printf("%-46s best %.3f s  median %.3f s  (%zu runs)\n", what, t.front(), t[t.size() / 2], t.size());
}

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  double hours = 1.0;
  double video_seconds = 30.0;
  int repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--hours") hours = std::atof(argv[i + 1]);
    if (a == "--video-seconds") video_seconds = std::atof(argv[i + 1]);
    if (a == "--repeats") repeats = std::max(1, std::atoi(argv[i + 1]));
  }
  std::printf("media_bench: %u hardware threads, load average from /proc/loadavg: ", std::max(1u, static_cast<unsigned>(sysconf(_SC_NPROCESSORS_ONLN))));
  std::fflush(stdout);
  shell("cat /proc/loadavg");

  // ---- 1. log_mel_400 of an hour of 16 kHz speech, one core ----
  {
    // Pin to one core: the kernels are single-threaded, and this makes "on one core" literal.
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(sched_getcpu(), &set);
    sched_setaffinity(0, sizeof set, &set);

    const auto speech = zsm::decode_audio(std::string(ZSM_FIXTURES_DIR) + "/audio/jfk.wav", 16000);
    const auto n = static_cast<std::size_t>(hours * 3600.0 * 16000.0);
    std::vector<float> audio(n);
    for (std::size_t i = 0; i < n; ++i) audio[i] = speech.samples[i % speech.samples.size()];
    std::printf("\n[1] %.2f h of 16 kHz audio (%zu samples, jfk.wav tiled), pinned to one core\n", hours, n);
    std::size_t frames = 0;
    const auto t400 = time_runs(repeats, [&] { frames = zsm::compute_log_mel_400(audio, 16000).rows; });
    print_runs("log_mel_400 (512-pt FFT, 64 bands)", t400);
    std::printf("    %zu frames; %.0fx real time; per hour: %.3f s (target <= 2 s): %s\n", frames,
                hours * 3600 / t400.front(), t400.front() / hours, t400.front() / hours <= 2.0 ? "MET" : "NOT MET");
    const auto tfb = time_runs(repeats, [&] { frames = zsm::kaldi_fbank(audio, 16000, {}).rows; });
    print_runs("Kaldi fbank (128 bins, 25/10 ms, povey)", tfb);
    std::printf("    %zu frames; per hour: %.3f s\n", frames, tfb.front() / hours);

    {
      // log_mel_512 at 44.1 kHz (a quarter hour, scaled to an hour: the work is linear in length).
      const auto speech44 = zsm::decode_audio(std::string(ZSM_FIXTURES_DIR) + "/audio/jfk.wav", 44100);
      const auto n44 = static_cast<std::size_t>(0.25 * hours * 3600.0 * 44100.0);
      std::vector<float> audio44(n44);
      for (std::size_t i = 0; i < n44; ++i) audio44[i] = speech44.samples[i % speech44.samples.size()];
      const auto t512 = time_runs(repeats, [&] { frames = zsm::compute_log_mel_512(audio44, 44100).rows; });
      print_runs("log_mel_512 of a quarter of it at 44.1 kHz", t512);
      std::printf("    %zu frames; per hour of 44.1 kHz audio: %.3f s\n", frames, t512.front() * 4 / hours);
    }

    cpu_set_t all;
    CPU_ZERO(&all);
    for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &all);
    sched_setaffinity(0, sizeof all, &all);
  }

  // ---- 2. video decode vs ffmpeg -f null ----
  {
    const auto dir = std::filesystem::temp_directory_path() / ("zsm_media_bench_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "testsrc_720p.mp4").string();
    char gen[512];
    std::snprintf(gen, sizeof gen,
                  "ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=duration=%g:size=1280x720:rate=30 "
                  "-c:v libx264 -preset veryfast -pix_fmt yuv420p '%s'",
                  video_seconds, file.c_str());
    std::printf("\n[2] video: %g s 1280x720 30 fps H.264 from testsrc (%s)\n", video_seconds, file.c_str());
    if (shell(gen) != 0) {
      std::printf("    cannot generate the test video with the ffmpeg CLI; skipped\n");
    } else {
      const std::string ffmpeg = "ffmpeg -hide_banner -loglevel error -i '" + file + "' -f null -";
      const auto tff = time_runs(repeats, [&] { shell(ffmpeg); });
      print_runs("ffmpeg -i FILE -f null - (wall, incl. start)", tff);
      int frames = 0;
      auto decode = [&](bool bgr) {
        zsm::VideoDecoderOptions o;
        o.convert_to_bgr = bgr;
        zsm::VideoDecoder dec(file, o);
        zsm::VideoFrame f;
        frames = 0;
        while (dec.next(f)) ++frames;
      };
      const auto tonly = time_runs(repeats, [&] { decode(false); });
      print_runs("VideoDecoder, decode only", tonly);
      const auto tbgr = time_runs(repeats, [&] { decode(true); });
      print_runs("VideoDecoder, decode + BGR cv::Mat", tbgr);
      std::size_t times = 0;
      const auto tpk = time_runs(repeats, [&] { times = zsm::video_frame_times(file).size(); });
      print_runs("video_frame_times (packets only, no decode)", tpk);
      std::printf("    %zu frame times\n", times);
      std::printf("    %d frames; ratio to ffmpeg (best of runs): decode only %.2fx (target <= 1.2x: %s), with BGR %.2fx\n",
                  frames, tonly.front() / tff.front(), tonly.front() / tff.front() <= 1.2 ? "MET" : "NOT MET",
                  tbgr.front() / tff.front());
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  return 0;
}
