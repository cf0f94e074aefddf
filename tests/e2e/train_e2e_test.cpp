// `zsm-pipeline train` end to end: synth-corpus -> ingest -> train (a small config file), resume,
// and the errors a user can cause. Runs the real binary.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/support/free_port.h"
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

  // Training again into it without --resume would replace it (and orphan its banks): refused.
  const std::string before = read_text(model);
  rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                       " --epochs 1 --seed 4",
                   &out, true);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find(model.string() + ": exists: --resume continues its run"), std::string::npos) << out;
  EXPECT_EQ(read_text(model), before);

  std::string json_out;  // stdout alone: one JSON object
  rc = run_command(binary_path() + " -q train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                       " --epochs 2 --resume --json",
                   &json_out, false);
  ASSERT_EQ(rc, 0) << json_out;
  EXPECT_EQ(count_lines(csv), 3u);
  const auto summary = nlohmann::json::parse(json_out);
  EXPECT_EQ(summary["ok"], true);
  EXPECT_EQ(summary["model"], model.string());
  EXPECT_TRUE(summary["dev_l1"].is_number()) << json_out;  // the corpus has dev intervals
  EXPECT_EQ(summary["hash"].get<std::string>().size(), 32u);

  // A losses CSV of an older zsm-pipeline (no motion columns) is rewritten with today's header when
  // a run resumes, its rows' values kept under their names, the missing ones empty.
  {
    const std::string text = read_text(csv);
    const auto header_end = text.find('\n');
    const auto first_row_end = text.find('\n', header_end + 1);
    auto drop = [](const std::string& line) {  // the four motion columns, before "seconds"
      auto fields = std::vector<std::string>();
      std::string f;
      for (char c : line + ",") {
        if (c == ',') fields.push_back(f), f.clear();
        else f += c;
      }
      std::string kept;
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (i < 10 || i > 13) kept += (kept.empty() ? "" : ",") + fields[i];
      return kept;
    };
    const std::string old_header = drop(text.substr(0, header_end));
    ASSERT_EQ(old_header, "epoch,step,l_rec,l_adv,l_dis,dis_r2,lambda,lr,dev_l1,dev_l1_mean_pose,seconds");
    const std::string old_row = drop(text.substr(header_end + 1, first_row_end - header_end - 1));
    std::ofstream(csv, std::ios::trunc) << old_header << "\n" << old_row << "\n";
    rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                         " --epochs 3 --resume",
                     &out, true);
    ASSERT_EQ(rc, 0) << out;
    const std::string now = read_text(csv);
    EXPECT_EQ(now.substr(0, now.find('\n')), text.substr(0, header_end));
    const std::string row = now.substr(now.find('\n') + 1, now.find('\n', now.find('\n') + 1) - now.find('\n') - 1);
    const std::string seconds = old_row.substr(old_row.rfind(',') + 1);
    EXPECT_EQ(row, old_row.substr(0, old_row.rfind(',')) + ",,,,," + seconds) << now;
    EXPECT_EQ(count_lines(csv), 3u) << now;  // the header, the old row, epoch 3's
  }

  // Resuming with another config is refused with a message naming the checkpoint.
  rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config cpu --out " + model.string() + " --epochs 4 --resume",
                   &out, true);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find(model.string()), std::string::npos) << out;
  EXPECT_NE(out.find("config"), std::string::npos) << out;
  // So are other style modalities or another seed (they were ignored), the checkpoint kept.
  const std::string kept = read_text(model);
  for (const auto& [flag, message] :
       {std::pair<std::string, std::string>{"--style-modalities text,speech", "the checkpoint's style encoder reads text,speech,pose, not text,speech"},
        {"--seed 9", "the checkpoint was trained with --seed 3, not 9"}}) {
    rc = run_command(binary_path() + " train --db " + db() + " --threads 1 --config " + config_path() + " --out " + model.string() +
                         " --epochs 4 --resume " + flag,
                     &out, true);
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find(model.string() + ": --resume: " + message), std::string::npos) << out;
  }
  EXPECT_EQ(read_text(model), kept);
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

// The columns of a losses CSV but the last (seconds), as numbers, row after row.
std::vector<std::vector<double>> loss_columns(const fs::path& csv) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f.empty() ? -1 : std::stod(f));
    if (!row.empty()) row.pop_back();
    rows.push_back(row);
  }
  return rows;
}

TEST_F(TrainE2e, TwoRanksOnLoopbackTrainWhatOneProcessTrains) {
  const fs::path one = dir_->path() / "dp" / "one.zsm", two = dir_->path() / "dp" / "two.zsm";
  const std::string args = " train --db " + db() + " --threads 1 --config " + config_path() + " --epochs 2 --seed 5";
  std::string out;
  ASSERT_EQ(run_command(binary_path() + args + " --out " + one.string(), &out, true), 0) << out;
  // Both ranks at once (rank 1 in the background), each bounded by a hang guard; the flags for
  // rank 0, the environment (torchrun's variables) for rank 1.
  const fs::path logs = dir_->path() / "dp";
  const std::string port = std::to_string(free_port());
  const std::string script =
      "(WORLD_SIZE=2 RANK=1 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + port + " timeout -s KILL 240 " + binary_path() + args + " --out " +
      two.string() + " > " + (logs / "r1.out").string() + " 2> " + (logs / "r1.err").string() + "; echo $? > " +
      (logs / "r1.rc").string() + ") & timeout -s KILL 240 " + binary_path() + args + " --out " + two.string() +
      " --world-size 2 --rank 0 --master-port " + port + " > " + (logs / "r0.out").string() + " 2>&1; echo $? > " +
      (logs / "r0.rc").string() + "; wait";
  run_command(script, &out, true);
  ASSERT_EQ(read_text(logs / "r0.rc"), "0\n") << read_text(logs / "r0.out");
  ASSERT_EQ(read_text(logs / "r1.rc"), "0\n") << read_text(logs / "r1.err");
  EXPECT_NE(read_text(logs / "r0.out").find("data-parallel rank 0 of 2"), std::string::npos);
  EXPECT_EQ(read_text(logs / "r1.out"), "");  // rank 1 prints no summary and writes nothing
  EXPECT_TRUE(fs::exists(two));
  const auto a = loss_columns(fs::path(one).replace_extension(".losses.csv"));
  const auto b = loss_columns(fs::path(two).replace_extension(".losses.csv"));
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size());
    for (std::size_t c = 0; c < a[r].size(); ++c) EXPECT_NEAR(a[r][c], b[r][c], 2e-4 * (1 + std::abs(a[r][c]))) << "row " << r << " column " << c;
  }
  // The checkpoint records the world size it was trained at.
  EXPECT_NE(read_text(two).find("\"world_size\": 2"), std::string::npos);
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
