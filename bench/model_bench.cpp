// ZS-MSTM speed: samples per second of a training step (one discriminator + one generator
// update) and milliseconds per 64-frame segment at inference (content + generator, one segment at
// a time, style precomputed), for the cpu and paper configs at 1 and 2 threads. Plain main that
// prints a table; inputs are random features of the right shapes (speed does not depend on them).
//   model_bench [--quick] [--configs cpu,paper,toy-like-file.json]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/random_intervals.h"
#include "model/interval_features.h"
#include "model/model_config.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"

namespace {

using Clock = std::chrono::steady_clock;

using zsm::bench::random_intervals;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<std::string> configs = {"cpu", "paper"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    if (a == "--configs" && i + 1 < argc) {
      configs.clear();
      std::string list = argv[++i], item;
      for (char ch : list + ",") {
        if (ch == ',') {
          if (!item.empty()) configs.push_back(item);
          item.clear();
        } else {
          item += ch;
        }
      }
    }
  }
  // `zsm-pipeline train` runs libtorch with OMP_WAIT_POLICY=PASSIVE (cli/omp_wait_policy.h): libgomp
  // reads it when it loads, before main, so the bench cannot set it for itself.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr)
    std::printf("note: OMP_WAIT_POLICY is unset: libgomp's spinning threads fight OpenBLAS's for the cores; run with "
                "OMP_WAIT_POLICY=PASSIVE for train's figures (on 2026-12-24's 2-core machine, 2 threads: 47 samples/s "
                "unset, against about 170 PASSIVE)\n");
  const auto dir = std::filesystem::temp_directory_path() / "zsm_model_bench";
  std::filesystem::create_directories(dir);
  std::printf("%-8s %7s %6s %10s %14s %16s\n", "config", "threads", "batch", "steps", "train samp/s", "infer ms/segment");
  for (const auto& name : configs) {
    zsm::ModelConfig c = zsm::load_model_config(name);
    const bool big = c.d_model >= 512;
    const int steps = quick ? 2 : (big ? 2 : 20);
    const int infer = quick ? 2 : (big ? 3 : 30);
    if (big) c.batch_size = 2;  // the paper batch (24) on 2 CPU cores would take minutes per step
    for (int threads : {1, 2}) {
      zsm::set_torch_threads(threads);
      zsm::TrainerOptions o;
      o.config = c;
      zsm::Trainer trainer(o, random_intervals(c, 4, 64 * 3, 1), {});
      trainer.step();  // warm-up (allocations, first-touch)
      auto t0 = Clock::now();
      for (int s = 0; s < steps; ++s) trainer.step();
      const double train_rate = steps * c.batch_size / seconds_since(t0);

      const std::string path = (dir / (c.name + ".zsm")).string();
      trainer.save(path);
      zsm::ZsmstmRunner runner(path);
      const auto segs = random_intervals(c, 1, 64, 2);
      const auto seg = zsm::slice_frames(segs[0], 0, 64);
      const auto style = runner.style_embedding({seg});
      runner.generate(seg, style);
      t0 = Clock::now();
      for (int s = 0; s < infer; ++s) runner.generate(seg, style);
      const double ms = 1000.0 * seconds_since(t0) / infer;
      std::printf("%-8s %7d %6d %10d %14.1f %16.2f\n", c.name.c_str(), threads, c.batch_size, steps, train_rate, ms);
      std::fflush(stdout);
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
