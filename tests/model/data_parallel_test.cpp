// Data-parallel training (model/data_parallel_group.h, model/trainer.h) on loopback: ranks are
// processes of tests/programs/data_parallel_training_main.cpp, started together by the test. With
// dropout 0, W ranks that split a global batch B reach the weights of one process with batch B (to
// float rounding, as Adam amplifies it), every rank holds the same weights, a resume continues at another world size,
// and a rank that dies or hangs makes the others exit with a message instead of hanging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/free_port.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using testing::free_port;

std::vector<float> read_weights(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> w(bytes.size() / sizeof(float));
  std::copy(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(w.size() * sizeof(float)), reinterpret_cast<char*>(w.data()));
  return w;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double l2_distance(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d += (static_cast<double>(a[i]) - b[i]) * (static_cast<double>(a[i]) - b[i]);
  return std::sqrt(d);
}

class DataParallelTest : public ::testing::Test {
 protected:
  // Starts `world` ranks at once (rank r with extra_args[r] appended), waits for all; every rank
  // is bounded by a hang guard far above any run's time. Rank r's weights: dir/<name>.r<r>.bin,
  // its stdout+stderr: dir/<name>.r<r>.log, its exit status: the returned vector.
  std::vector<int> run_ranks(const std::string& name, int world, const std::string& args,
                             const std::vector<std::string>& extra_args = {}) {
    const int port = free_port();
    std::ostringstream script;
    const auto rank_command = [&](int r) {
      const std::string stem = name + ".r" + std::to_string(r);
      std::ostringstream c;
      c << "(timeout -s KILL 240 " << ZSM_DATA_PARALLEL_TRAINING << " --world-size " << world << " --rank " << r << " --port " << port
        << " --out " << stem << ".bin " << args << " " << (r < static_cast<int>(extra_args.size()) ? extra_args[r] : "") << " > " << stem
        << ".log 2>&1; echo $? > " << stem << ".rc)";
      return c.str();
    };
    // Ranks 1.. in the background, rank 0 in the foreground; then a rank that stopped itself (its
    // pid file) is killed, and all are waited for.
    script << "cd " << dir.str() << " || exit 1; ";
    for (int r = 1; r < world; ++r) script << rank_command(r) << " & ";
    script << rank_command(0) << "; for f in " << name << ".r*.bin.pid; do [ -f \"$f\" ] && kill -9 $(cat \"$f\"); done; wait";
    std::string out;
    testing::run_command(script.str(), &out, true);
    std::vector<int> rcs;
    for (int r = 0; r < world; ++r) {
      const std::string rc = read_text(dir / (name + ".r" + std::to_string(r) + ".rc"));
      rcs.push_back(rc.empty() ? -1 : std::stoi(rc));
    }
    return rcs;
  }
  std::vector<float> weights(const std::string& name, int rank) { return read_weights(dir / (name + ".r" + std::to_string(rank) + ".bin")); }
  std::string log(const std::string& name, int rank) { return read_text(dir / (name + ".r" + std::to_string(rank) + ".log")); }

  testing::TempDir dir{"zsm_data_parallel"};
};

// How far two runs' weights are apart, as a fraction of how far training moved them (L2 over all
// weights). Float rounding does not stay small per weight: Adam divides each gradient by its own
// magnitude, so a weight whose gradient is near 0 follows the rounding, and its change feeds the
// next steps. Measured 2026-12-23 on an AMD EPYC (AVX-512), 6 steps, one process: OpenBLAS's
// SkylakeX kernels instead of its default Haswell ones (OPENBLAS_CORETYPE) put the weights 1.1 %
// of training's movement away (the largest single weight 0.0023 of 0.018 moved), exactly where 2
// ranks land; 3 ranks 0.01 %. The ranks' losses weighted equally instead of by their shares of the
// batch (a trial): 2 ranks 20 %, 3 ranks 17 %. A rank that trained on its own 4 samples without the
// all-reduce: 66 %. 5 % lies between.
constexpr double kTolerance = 0.05;

TEST_F(DataParallelTest, TwoAndThreeRanksReachTheWeightsOfOneProcessWithTheSameGlobalBatch) {
  ASSERT_EQ(run_ranks("untrained", 1, "--steps 0 --batch 7"), std::vector<int>{0});
  for (const std::string fader : {"linear", "confusion"}) {
    SCOPED_TRACE(fader);
    const std::string args = "--steps 6 --batch 7 --fader " + fader;  // 7: split 4 + 3, and 3 + 2 + 2
    ASSERT_EQ(run_ranks("one_" + fader, 1, args), std::vector<int>{0}) << log("one_" + fader, 0);
    ASSERT_EQ(run_ranks("two_" + fader, 2, args), (std::vector<int>{0, 0})) << log("two_" + fader, 0) << log("two_" + fader, 1);
    ASSERT_EQ(run_ranks("three_" + fader, 3, args), (std::vector<int>{0, 0, 0})) << log("three_" + fader, 0);
    const auto one = weights("one_" + fader, 0);
    ASSERT_FALSE(one.empty());
    const double moved = l2_distance(one, weights("untrained", 0));
    ASSERT_GT(moved, 0.1) << "training moved nothing";
    const double two = l2_distance(one, weights("two_" + fader, 0)) / moved, three = l2_distance(one, weights("three_" + fader, 0)) / moved;
    std::cout << fader << ": weight distance to one process, of training's movement (" << moved << "): 2 ranks " << two << ", 3 ranks "
              << three << "\n";
    EXPECT_LT(two, kTolerance);
    EXPECT_LT(three, kTolerance);
    // Every rank holds exactly the same weights, the discriminator's and its running state included
    // (flat_parameters has the parameters; the state enters the next steps' losses).
    EXPECT_EQ(weights("two_" + fader, 0), weights("two_" + fader, 1));
    EXPECT_EQ(weights("three_" + fader, 0), weights("three_" + fader, 2));
    // The dev L1, split over the ranks, is the single process's.
    EXPECT_EQ(log("two_" + fader, 0).substr(0, 10), log("one_" + fader, 0).substr(0, 10));
  }
}

TEST_F(DataParallelTest, AResumeContinuesAtAnotherWorldSize) {
  const std::string ckpt = (dir / "three_steps.zsm").string();
  ASSERT_EQ(run_ranks("straight", 1, "--steps 6"), std::vector<int>{0}) << log("straight", 0);
  ASSERT_EQ(run_ranks("first_half", 1, "--steps 3 --save " + ckpt), std::vector<int>{0}) << log("first_half", 0);
  ASSERT_EQ(run_ranks("second_half", 2, "--steps 3 --resume " + ckpt), (std::vector<int>{0, 0})) << log("second_half", 0);
  ASSERT_EQ(run_ranks("untrained", 1, "--steps 0"), std::vector<int>{0});
  const double moved = l2_distance(weights("straight", 0), weights("untrained", 0));
  ASSERT_GT(moved, 0.1) << "training moved nothing";
  EXPECT_LT(l2_distance(weights("straight", 0), weights("second_half", 0)) / moved, kTolerance);
  EXPECT_EQ(weights("second_half", 0), weights("second_half", 1));
}

TEST_F(DataParallelTest, ARankThatDiesMakesTheOtherExitWithAMessage) {
  const auto rcs = run_ranks("dies", 2, "--steps 6", {"", "--die-before-step 2"});
  EXPECT_EQ(rcs[1], 128 + 9) << log("dies", 1);  // killed by SIGKILL, as planned
  EXPECT_EQ(rcs[0], 1) << log("dies", 0);
  const std::string message = log("dies", 0);
  EXPECT_NE(message.find("data-parallel training, rank 0 of 2:"), std::string::npos) << message;
  EXPECT_NE(message.find("of step 2 failed: another rank exited or cannot be reached"), std::string::npos) << message;
}

TEST_F(DataParallelTest, ARankThatHangsMakesTheOtherExitAfterTheTimeout) {
  // Rank 1 stops itself (SIGSTOP) before step 2, and is killed once rank 0 has exited. Rank 0's
  // collective times out after 3 s and it exits with the message.
  const auto rcs = run_ranks("hangs", 2, "--steps 6 --timeout 3", {"", "--hang-before-step 2"});
  EXPECT_EQ(rcs[0], 1) << log("hangs", 0);
  const std::string message = log("hangs", 0);
  EXPECT_NE(message.find("data-parallel training, rank 0 of 2:"), std::string::npos) << message;
  EXPECT_NE(message.find("of step 2 timed out after --dist-timeout 3 s"), std::string::npos) << message;
}

TEST_F(DataParallelTest, ARankThatNeverJoinsMakesTheOtherExitAfterTheTimeout) {
  // A world of 2 whose rank 1 is never started: rank 0 gives up joining after 2 s.
  const int port = free_port();
  std::string out;
  const int rc = testing::run_command("timeout -s KILL 120 " + std::string(ZSM_DATA_PARALLEL_TRAINING) + " --world-size 2 --rank 0 --port " +
                                          std::to_string(port) + " --timeout 2 --out " + (dir / "alone.bin").string(),
                                      &out, true);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("rank 0 of 2"), std::string::npos) << out;
  EXPECT_NE(out.find("within 2 s"), std::string::npos) << out;
}

}  // namespace
}  // namespace zsm
