// `zsm-pipeline train` end to end: synth-corpus -> ingest -> train (a small config file), resume,
// and the errors a user can cause. Runs the real binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

class TrainE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_train_e2e");
    std::string out;
    const std::string bin = binary_path();
    ASSERT_EQ(run_command(bin + " -q synth-corpus --out " + (dir_->path() / "corpus").string() +
                              " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 4 --no-audio-files --threads 2",
                          &out, true),
              0)
        << out;
    ASSERT_EQ(run_command(bin + " -q ingest " + (dir_->path() / "corpus").string() + " --db " + db(), &out, true), 0) << out;
    write_small_model_config(config_path(), 32, 32);
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string db() { return (dir_->path() / "catalog.db").string(); }
  static std::string config_path() { return (dir_->path() / "tiny.json").string(); }
  static std::string train(const std::string& args, std::string* out) {
    run_command(binary_path() + " train --db " + db() + " --threads 1 " + args, out, true);
    return *out;
  }
  static TempDir* dir_;
};
TempDir* TrainE2e::dir_ = nullptr;

TEST_F(TrainE2e, TrainsWritesCheckpointAndLossCurvesThenResumes) {
  const fs::path model = dir_->path() / "models" / "tiny.zsm";
  std::string out;
  int rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                           " --epochs 1 --seed 3",
                       &out, true);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::exists(model));
  const fs::path csv = dir_->path() / "models" / "tiny.losses.csv";
  ASSERT_TRUE(fs::exists(csv)) << out;
  EXPECT_EQ(read_text(csv).substr(0, 60), "epoch,step,l_rec,l_adv,l_dis,dis_r2,lambda,lr,dev_l1,dev_l1_");
  EXPECT_NE(out.find("train: epoch 1/1 l_rec "), std::string::npos) << out;  // the fader's figures per epoch, logged
  EXPECT_NE(out.find("discriminator R^2 "), std::string::npos) << out;
  EXPECT_EQ(count_lines(csv), 2u);
  EXPECT_NE(out.find("hash "), std::string::npos) << out;
  EXPECT_NE(out.find("mean_pose_dev_l1 "), std::string::npos) << out;
  EXPECT_NE(out.find("2 seen speakers of 3"), std::string::npos) << out;  // the unseen one is not trained on
  EXPECT_NE(out.find("threads"), std::string::npos) << out;

  rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                       " --epochs 2 --resume",
                   &out, true);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(count_lines(csv), 3u);

  // Resuming with another config is refused with a message naming the checkpoint.
  rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config cpu --out " + model.string() + " --epochs 3 --resume",
                   &out, true);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find(model.string()), std::string::npos) << out;
  EXPECT_NE(out.find("config"), std::string::npos) << out;
}

TEST_F(TrainE2e, StyleAblationTrains) {
  std::string out;
  const fs::path model = dir_->path() / "no_text.zsm";
  const int rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " +
                                 model.string() + " --epochs 1 --style-modalities speech,pose",
                             &out, true);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("style from speech,pose"), std::string::npos) << out;
}

TEST_F(TrainE2e, UserErrorsSayWhatAndWhere) {
  std::string out;
  train("--out " + (dir_->path() / "x.zsm").string() + " --device cuda", &out);
  EXPECT_NE(out.find("CPU-only"), std::string::npos) << out;

  train("--out " + (dir_->path() / "x.zsm").string() + " --style-modalities text,gaze", &out);
  EXPECT_NE(out.find("gaze"), std::string::npos) << out;

  const std::string bad = (dir_->path() / "bad.json").string();
  std::ofstream(bad) << "{\"name\": \"x\"}";
  train("--out " + (dir_->path() / "x.zsm").string() + " --config " + bad, &out);
  EXPECT_NE(out.find(bad), std::string::npos) << out;
  EXPECT_NE(out.find("missing key"), std::string::npos) << out;

  train("--out " + (dir_->path() / "never.zsm").string() + " --resume --config " + config_path(), &out);
  EXPECT_NE(out.find("no checkpoint to resume"), std::string::npos) << out;

  std::string out2;
  const int rc = run_command(binary_path() + " train --db " + (dir_->path() / "absent.db").string() + " --out x.zsm", &out2, true);
  EXPECT_EQ(rc, 1) << out2;
  EXPECT_NE(out2.find("absent.db"), std::string::npos) << out2;
}

}  // namespace
}  // namespace zsm::testing
