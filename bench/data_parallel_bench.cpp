// Data-parallel training speed on this machine: samples per second of the cpu config's training
// step at world size 1 and 2 (ranks are processes of this program on loopback, each on one libtorch
// thread, the global batch the config's), and where a step's time goes (model/trainer.h StepSeconds:
// forward with the fader's discriminator, backward, all-reduce, optimiser; rank 0's means, the
// all-reduce including the wait for the slower rank), and one all-reduce of the weights' size alone
// (the collective's own cost, the ranks lined up by a barrier first). Plain main that prints a table; random
// features of the right shapes (speed does not depend on them).
//   data_parallel_bench [--config cpu] [--steps 12] [--world-sizes 1,2]
// (internally: --rank R --world-size W --port P runs one rank and prints its figures on stdout)
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "bench/random_intervals.h"
#include "core/child_process.h"
#include "model/data_parallel_group.h"
#include "model/model_config.h"
#include "model/trainer.h"

namespace {

using Clock = std::chrono::steady_clock;

struct RankFigures {
  double samples_per_second = 0, forward = 0, backward = 0, all_reduce = 0, optimiser = 0, step = 0;
  double weights = 0;  // floats (the gradients all-reduced per step are the generator side's share)
  double bare_all_reduce = 0;  // seconds for one all-reduce of that many floats, ranks lined up by a barrier
};

// One rank: warm-up steps, then `steps` timed ones, then the all-reduce alone; prints
// "rate forward backward all_reduce optimiser step weights bare_all_reduce".
int run_rank(const std::string& config_name, int world, int rank, int port, int steps) {
  zsm::set_torch_threads(1);
  zsm::ModelConfig c = zsm::load_model_config(config_name);
  zsm::TrainerOptions o;
  o.config = c;
  if (world > 1) {
    zsm::DataParallelOptions dp;
    dp.world_size = world;
    dp.rank = rank;
    dp.master_port = port;
    o.group = zsm::DataParallelGroup::connect(dp);
  }
  // Enough segments for the global batch at every step: 16 intervals of 3 windows at hop 10.
  zsm::Trainer trainer(o, zsm::bench::random_intervals(c, 16, 64 * 3, 1), {});
  for (int s = 0; s < 2; ++s) trainer.step();  // warm-up (allocations, first-touch, connections)
  RankFigures f;
  const auto t0 = Clock::now();
  for (int s = 0; s < steps; ++s) {
    const auto l = trainer.step();
    f.forward += l.seconds.forward / steps;
    f.backward += l.seconds.backward / steps;
    f.all_reduce += l.seconds.all_reduce / steps;
    f.optimiser += l.seconds.optimiser / steps;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  f.step = seconds / steps;
  const auto weights = trainer.flat_parameters().size();
  if (o.group) {  // the collective alone: a buffer of every weight, after a barrier
    std::vector<at::Tensor> buffer{torch::ones({static_cast<std::int64_t>(weights)})};
    constexpr int kRepeats = 10;
    double total = 0;
    for (int k = 0; k < kRepeats; ++k) {
      o.group->barrier("bench barrier");
      const auto a0 = Clock::now();
      o.group->all_reduce_sum(buffer, "bench all-reduce");
      total += std::chrono::duration<double>(Clock::now() - a0).count();
    }
    f.bare_all_reduce = total / kRepeats;
  }
  f.samples_per_second = steps * static_cast<double>(c.batch_size) / seconds;
  std::printf("%.6f %.6f %.6f %.6f %.6f %.6f %zu %.6f\n", f.samples_per_second, f.forward, f.backward, f.all_reduce, f.optimiser, f.step,
              weights, f.bare_all_reduce);
  return 0;
}

// Starts `world` ranks of this program and reads each one's figures.
std::vector<RankFigures> run_world(const std::string& self, const std::string& config, int world, int port, int steps) {
  std::vector<zsm::ChildProcess> ranks;
  for (int r = 0; r < world; ++r)
    ranks.push_back(zsm::ChildProcess::spawn(self, {"--config", config, "--world-size", std::to_string(world), "--rank", std::to_string(r),
                                                    "--port", std::to_string(port), "--steps", std::to_string(steps)}));
  std::vector<RankFigures> out;
  for (auto& child : ranks) {
    std::string text;
    char buffer[256];
    ssize_t n;
    while ((n = ::read(child.fd(), buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
    const std::string exit = child.stop();
    RankFigures f;
    std::istringstream in(text);
    if (!(in >> f.samples_per_second >> f.forward >> f.backward >> f.all_reduce >> f.optimiser >> f.step >> f.weights >> f.bare_all_reduce)) {
      std::fprintf(stderr, "data_parallel_bench: a rank of world size %d gave no figures (%s)\n", world, exit.c_str());
      std::exit(1);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config = "cpu", world_sizes = "1,2";
  int world = 0, rank = 0, port = 29400 + static_cast<int>(::getpid() % 500), steps = 12;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--config") config = v;
    else if (a == "--world-sizes") world_sizes = v;
    else if (a == "--world-size") world = std::stoi(v);
    else if (a == "--rank") rank = std::stoi(v);
    else if (a == "--port") port = std::stoi(v);
    else if (a == "--steps") steps = std::stoi(v);
  }
  try {
    if (world > 0) return run_rank(config, world, rank, port, steps);
    std::printf("config %s, global batch %d, 1 libtorch thread per rank, %d timed steps; rank 0's means (ms per step)\n", config.c_str(),
                zsm::load_model_config(config).batch_size, steps);
    std::printf("%5s %12s %10s %9s %9s %10s %10s %10s %11s\n", "world", "samples/s", "speed-up", "step", "forward", "backward",
                "all-reduce", "optimiser", "all-red. %");
    std::printf("(load average at the start: %s)\n", [] {
      double load[3] = {0, 0, 0};
      if (::getloadavg(load, 3) < 0) return std::string("unknown");
      char b[64];
      std::snprintf(b, sizeof b, "%.2f %.2f %.2f", load[0], load[1], load[2]);
      return std::string(b);
    }().c_str());
    double single = 0;
    std::istringstream list(world_sizes);
    for (std::string item; std::getline(list, item, ',');) {
      const int w = std::stoi(item);
      const auto figures = run_world("/proc/self/exe", config, w, port++, steps);
      const RankFigures& f = figures[0];
      if (w == 1) single = f.samples_per_second;
      std::printf("%5d %12.1f %10.2f %9.1f %9.1f %10.1f %10.1f %10.1f %10.1f%%\n", w, f.samples_per_second,
                  single > 0 ? f.samples_per_second / single : 0.0, 1000 * f.step, 1000 * f.forward, 1000 * f.backward, 1000 * f.all_reduce,
                  1000 * f.optimiser, 100 * f.all_reduce / f.step);
      if (w > 1)
        std::printf("      (one all-reduce of all %.2f M weights alone, ranks lined up by a barrier: %.1f ms)\n", f.weights / 1e6,
                    1000 * f.bare_all_reduce);
      if (w == 1) std::printf("      (%.2f M weights, generator and discriminator: %.1f MB of float32 gradients at most per all-reduce)\n",
                              f.weights / 1e6, 4 * f.weights / 1e6);
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "data_parallel_bench: %s\n", e.what());
    return 1;
  }
}
