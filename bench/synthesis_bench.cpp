// Whole-interval synthesis speed: one minute of gestures (900 frames at 15 fps) in a bank style,
// style lookup included (a bank file with a few speakers, a mixed spec resolved through
// BankStyleResolver), for the cpu config and the paper config, at 1 and 2 threads. The weights are
// a fresh model's (speed does not depend on them); inputs are random features of the right shapes.
// Plain main that prints a table.
//   synthesis_bench [--quick] [--configs cpu,paper] [--frames 900]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/interval_synthesis.h"
#include "model/model_config.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "nodes/bank_style_resolver.h"
#include "storage/style_bank.h"

namespace {

using Clock = std::chrono::steady_clock;

zsm::IntervalFeatures random_interval(const zsm::ModelConfig& c, std::size_t frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  zsm::IntervalFeatures f;
  f.speaker = "bench";
  f.interval_id = std::to_string(seed);
  f.text = zsm::Array2D<float>(frames, static_cast<std::size_t>(c.text_dim));
  f.mel = zsm::Array2D<float>(frames, static_cast<std::size_t>(c.mel_window_frames * c.mel_bins));
  f.pose = zsm::Array2D<float>(frames, static_cast<std::size_t>(c.pose_dim()));
  for (auto* a : {&f.text, &f.mel, &f.pose})
    for (auto& v : a->values) v = n(rng);
  return f;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  for (char ch : list + ",") {
    if (ch != ',') {
      item += ch;
    } else if (!item.empty()) {
      out.push_back(item);
      item.clear();
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::size_t frames = 900;
  std::vector<std::string> configs = {"cpu", "paper"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    if (a == "--configs" && i + 1 < argc) configs = split_list(argv[++i]);
    if (a == "--frames" && i + 1 < argc) frames = static_cast<std::size_t>(std::stoul(argv[++i]));
  }
  const auto dir = std::filesystem::temp_directory_path() / "zsm_synthesis_bench";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::printf("%-8s %7s %7s %8s %12s %14s %12s\n", "config", "threads", "frames", "windows", "lookup ms", "synthesis s",
              "x real time");
  for (const auto& name : configs) {
    zsm::ModelConfig c = zsm::load_model_config(name);
    const bool big = c.d_model >= 512;
    const int repeats = quick || big ? 1 : 5;
    zsm::TrainerOptions o;
    o.config = c;
    if (big) o.config.batch_size = 2;
    const std::string model = (dir / (c.name + ".zsm")).string();
    {
      std::vector<zsm::IntervalFeatures> train;
      for (std::uint32_t s = 0; s < 2; ++s) train.push_back(random_interval(c, 64 * 2, s + 1));
      zsm::Trainer trainer(o, train, {});
      trainer.save(model);
    }
    zsm::ZsmstmRunner runner(model);

    // A bank of a few speakers with this model's style width.
    const std::string bank_path = (dir / (c.name + ".bank")).string();
    {
      zsm::StyleBank bank = zsm::StyleBank::open(bank_path);
      std::mt19937 rng(7);
      std::normal_distribution<float> n(0.f, 1.f);
      std::vector<zsm::StyleBankSpeakerRecord> speakers;
      for (int s = 0; s < 8; ++s) {
        zsm::StyleBankSpeakerRecord r{"speaker" + std::to_string(s), "seen", "catalog", 20, {}};
        for (std::size_t k = 0; k < 20; ++k) {
          zsm::StyleBankSegmentVector v{std::to_string(s), "train", 10 * k, std::vector<float>(runner.style_dim())};
          for (auto& x : v.values) x = n(rng);
          r.vectors.push_back(std::move(v));
        }
        speakers.push_back(std::move(r));
      }
      bank.put_speakers({"bench", "text,speech,pose", runner.style_dim()}, speakers);
    }
    const auto content = random_interval(c, frames, 99);
    const auto windows = zsm::synthesis_window_starts(frames, zsm::default_windowing(static_cast<std::size_t>(c.segment_frames))).size();
    for (int threads : {1, 2}) {
      zsm::set_torch_threads(threads);
      // Warm-up (allocations, first touch).
      (void)zsm::synthesize_interval(runner, zsm::slice_frames(content, 0, static_cast<std::size_t>(c.segment_frames)),
                                     std::vector<float>(runner.style_dim(), 0.f));
      double lookup_s = 0, total_s = 0;
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        const zsm::StyleBank bank = zsm::StyleBank::open_read_only(bank_path);
        const zsm::BankStyleResolver resolver(bank);
        const auto style = resolver.resolve("speaker1*0.7+speaker2*0.3", 1.5);
        lookup_s += seconds_since(t0);
        const auto pose = zsm::synthesize_interval(runner, content, style);
        total_s += seconds_since(t0);
        if (pose.rows != frames) std::fprintf(stderr, "synthesis_bench: got %zu frames, not %zu\n", pose.rows, frames);
      }
      const double seconds = total_s / repeats;
      std::printf("%-8s %7d %7zu %8zu %12.2f %14.3f %12.1f\n", c.name.c_str(), threads, frames, windows,
                  1000.0 * lookup_s / repeats, seconds, static_cast<double>(frames) / 15.0 / seconds);
      std::fflush(stdout);
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
