// One rank of a data-parallel run of the model/trainer.h Trainer on the toy corpus of
// tests/model/toy_gesture_corpus.h (the same data in every rank), for tests/model/data_parallel_test.
// Trains --steps steps (dropout 0, so that any world size follows the single process run) and writes
// this rank's weights (model/trainer.h flat_parameters, float32) to --out. --world-size 1 joins no
// group. --die-before-step N kills this process (SIGKILL) and --hang-before-step N stops it (SIGSTOP,
// after writing its pid to <out>.pid for the test to kill it) before its step N: a rank that dies
// or hangs. --save FILE writes the checkpoint after the last
// step (rank 0); --resume FILE continues one. Exit status 1 with the error on stderr.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "core/error.h"
#include "model/data_parallel_group.h"
#include "model/trainer.h"
#include "tests/model/toy_gesture_corpus.h"

namespace {

std::vector<zsm::IntervalFeatures> toy_split(const std::string& split, std::uint32_t seed0, int per_speaker) {
  std::vector<zsm::IntervalFeatures> out;
  const auto styles = zsm::testing::toy_styles();
  for (std::size_t s = 0; s < styles.size(); ++s)
    for (int k = 0; k < per_speaker; ++k)
      out.push_back(zsm::testing::toy_interval(styles[s], 96, seed0 + static_cast<std::uint32_t>(s * 100 + static_cast<std::size_t>(k)), split, 1.f));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a = {{"--world-size", "1"}, {"--rank", "0"}, {"--port", "29500"}, {"--steps", "4"},
                                          {"--batch", "8"}, {"--fader", "linear"}, {"--timeout", "60"}, {"--out", ""},
                                          {"--die-before-step", "-1"}, {"--hang-before-step", "-1"}, {"--save", ""}, {"--resume", ""}};
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!a.count(argv[i])) {
      std::cerr << "unknown flag " << argv[i] << "\n";
      return 2;
    }
    a[argv[i]] = argv[i + 1];
  }
  try {
    zsm::set_torch_threads(1);
    zsm::DataParallelOptions dp;
    dp.world_size = std::stoi(a["--world-size"]);
    dp.rank = std::stoi(a["--rank"]);
    dp.master_port = std::stoi(a["--port"]);
    dp.timeout = std::chrono::seconds(std::stoi(a["--timeout"]));
    zsm::TrainerOptions o;
    o.config = zsm::testing::toy_config();
    o.config.batch_size = std::stoi(a["--batch"]);
    o.config.dropout = 0;
    o.config.fader_loss = a["--fader"];
    o.config.dis_steps = 2;
    o.config.warmup_steps = 0;    // the full learning rate at once: a few steps move the weights
    o.config.lambda_step = 0.05;  // the adversarial term counts from the second step on
    o.config.lambda_max = 0.5;
    o.seed = 11;
    o.manifest_json = R"({"db":"toy"})";
    if (dp.world_size > 1) o.group = zsm::DataParallelGroup::connect(dp);
    auto train = toy_split("train", 1, 2), dev = toy_split("dev", 500, 1);
    zsm::Trainer trainer = a["--resume"].empty()
                               ? zsm::Trainer(o, std::move(train), std::move(dev))
                               : zsm::Trainer::resume(a["--resume"], o.config, std::move(train), std::move(dev), "cpu", o.group);
    const int steps = std::stoi(a["--steps"]), die = std::stoi(a["--die-before-step"]), hang = std::stoi(a["--hang-before-step"]);
    for (int s = 0; s < steps; ++s) {
      if (s == die) std::raise(SIGKILL);
      if (s == hang) {
        std::ofstream(a["--out"] + ".pid") << ::getpid() << "\n";
        std::raise(SIGSTOP);
      }
      trainer.step();
    }
    const double dev_l1 = trainer.dev_l1();  // a collective too
    if (!a["--save"].empty() && dp.rank == 0) trainer.save(a["--save"]);
    const auto weights = trainer.flat_parameters();
    std::ofstream out(a["--out"], std::ios::binary);
    out.write(reinterpret_cast<const char*>(weights.data()), static_cast<std::streamsize>(weights.size() * sizeof(float)));
    if (!out) throw zsm::Error(a["--out"] + ": cannot write");
    std::cout << "dev_l1 " << dev_l1 << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
