#include "model/checkpoint_info.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "tests/model/toy_gesture_corpus.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<IntervalFeatures> toy_split(const std::string& split, std::uint32_t seed0, int per_speaker, std::size_t frames) {
  std::vector<IntervalFeatures> out;
  const auto styles = testing::toy_styles();
  for (std::size_t s = 0; s < 2; ++s)
    for (int k = 0; k < per_speaker; ++k)
      out.push_back(testing::toy_interval(styles[s * 3], frames, seed0 + static_cast<std::uint32_t>(s * 100 + static_cast<std::size_t>(k)), split));
  return out;
}

TrainerOptions toy_options() {
  TrainerOptions o;
  o.config = testing::toy_config();
  o.config.batch_size = 8;
  o.seed = 5;
  o.manifest_json = R"({"db":"toy"})";
  return o;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override { set_torch_threads(1); }
  testing::TempDir dir;
};

TEST_F(CheckpointTest, RoundTripKeepsEverythingAndVerifiesTheHash) {
  Trainer trainer(toy_options(), toy_split("train", 1, 2, 128), toy_split("dev", 50, 1, 128));
  trainer.step();
  trainer.step();
  const std::string path = (dir / "m.zsm").string();
  const std::string hash = trainer.save(path);
  ASSERT_EQ(hash.size(), 32u);

  const CheckpointInfo info = read_checkpoint_info(path);
  EXPECT_EQ(info.content_hash, hash);
  EXPECT_EQ(info.config, toy_options().config);
  EXPECT_EQ(info.joints, (std::vector<int>{3, 6, 2}));
  EXPECT_EQ(info.steps, 2);
  EXPECT_EQ(info.style_modalities, StyleModalities{});
  EXPECT_EQ(info.stats.pose_mean, trainer.stats().pose_mean);
  EXPECT_EQ(nlohmann::json::parse(info.metadata_json).at("manifest").at("db"), "toy");

  // The runner loads it and generates the right shape.
  ZsmstmRunner runner(path);
  EXPECT_EQ(runner.info().content_hash, hash);
  const IntervalFeatures seg = slice_frames(toy_split("dev", 50, 1, 128)[0], 0, 32);
  const auto style = runner.style_embedding({seg});
  EXPECT_EQ(style.size(), static_cast<std::size_t>(toy_options().config.style_dim()));
  const Array2D<float> poses = runner.generate(seg, style);
  EXPECT_EQ(poses.rows, 32u);
  EXPECT_EQ(poses.cols, 6u);
}

TEST_F(CheckpointTest, CorruptedTruncatedAndForeignFilesFailClearly) {
  Trainer trainer(toy_options(), toy_split("train", 1, 2, 128), {});
  const std::string path = (dir / "m.zsm").string();
  trainer.save(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  auto write = [&](const std::string& name, const std::string& content) {
    const std::string p = (dir / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x55);
  const std::string corrupted = write("corrupted.zsm", flipped);
  EXPECT_NE(message_of([&] { read_checkpoint_info(corrupted); }).find("content hash mismatch"), std::string::npos);
  EXPECT_NE(message_of([&] { ZsmstmRunner r(corrupted); }).find(corrupted), std::string::npos);

  const std::string truncated = write("truncated.zsm", bytes.substr(0, bytes.size() / 3));
  EXPECT_NE(message_of([&] { read_checkpoint_info(truncated); }).find("truncated"), std::string::npos);

  const std::string foreign = write("foreign.zsm", "PK\x03\x04 not a checkpoint at all");
  EXPECT_NE(message_of([&] { read_checkpoint_info(foreign); }).find("not a ZS-MSTM checkpoint"), std::string::npos);
  EXPECT_NE(message_of([&] { read_checkpoint_info((dir / "absent.zsm").string()); }).find("cannot read"), std::string::npos);
}

TEST_F(CheckpointTest, ResumingWithAnotherConfigFails) {
  Trainer trainer(toy_options(), toy_split("train", 1, 2, 128), {});
  const std::string path = (dir / "m.zsm").string();
  trainer.save(path);
  ModelConfig other = toy_options().config;
  other.d_model = 64;
  const std::string msg = message_of([&] { Trainer::resume(path, other, toy_split("train", 1, 2, 128), {}); });
  EXPECT_NE(msg.find(path), std::string::npos);
  EXPECT_NE(msg.find("config"), std::string::npos) << msg;
  EXPECT_EQ(message_of([&] { Trainer::resume(path, toy_options().config, toy_split("train", 1, 2, 128), {}); }), "");
}

TEST_F(CheckpointTest, WeightsThatDoNotFitTheStoredConfigFail) {
  // A file whose metadata claims one config and whose weights come from another (a hand-edited or
  // mixed-up file): loading must name the file, not crash.
  Trainer trainer(toy_options(), toy_split("train", 1, 2, 128), {});
  const std::string path = (dir / "m.zsm").string();
  trainer.save(path);
  CheckpointFile file = read_checkpoint_file(path);
  auto meta = nlohmann::json::parse(file.metadata_json);
  meta["config"]["d_model"] = 64;
  const std::string mixed = (dir / "mixed.zsm").string();
  write_checkpoint_file(mixed, meta.dump(), file.weights, file.optimizer_state);
  const std::string msg = message_of([&] { ZsmstmRunner r(mixed); });
  EXPECT_NE(msg.find(mixed), std::string::npos) << msg;
  EXPECT_NE(msg.find("do not fit"), std::string::npos) << msg;
}

TEST_F(CheckpointTest, SavingTheSameStateGivesTheSameHash) {
  Trainer trainer(toy_options(), toy_split("train", 1, 2, 128), {});
  trainer.step();
  const std::string a = trainer.save((dir / "a.zsm").string());
  Trainer resumed = Trainer::resume((dir / "a.zsm").string(), toy_options().config, toy_split("train", 1, 2, 128), {});
  EXPECT_EQ(resumed.save((dir / "b.zsm").string()), a);
  resumed.step();
  EXPECT_NE(resumed.save((dir / "c.zsm").string()), a);
}

TEST_F(CheckpointTest, ResumeIsExact) {
  const int n = 7, k = 3;
  Trainer straight(toy_options(), toy_split("train", 1, 2, 160), {});
  for (int i = 0; i < n; ++i) straight.step();

  Trainer first(toy_options(), toy_split("train", 1, 2, 160), {});
  for (int i = 0; i < k; ++i) first.step();
  const std::string path = (dir / "half.zsm").string();
  first.save(path);
  Trainer resumed = Trainer::resume(path, toy_options().config, toy_split("train", 1, 2, 160), {});
  EXPECT_EQ(resumed.steps_done(), k);
  for (int i = k; i < n; ++i) resumed.step();

  const auto a = straight.flat_parameters(), b = resumed.flat_parameters();
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_EQ(differ, 0u) << "of " << a.size() << " weights";
  // And training did move the weights (the comparison above is not trivially true).
  Trainer fresh(toy_options(), toy_split("train", 1, 2, 160), {});
  const auto c = fresh.flat_parameters();
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved += a[i] != c[i];
  EXPECT_GT(moved, a.size() / 2);
}

// The training state's numbers went through get<int>() and get<std::int64_t>() whatever they were:
// "epochs": 1e300 is a double-to-int conversion out of range (undefined behaviour), the case
// fuzz/checkpoint_fuzz.cpp found for the config's joints.
TEST_F(CheckpointTest, TrainingStateNumbersThatAreNoIntegersAreInvalidMetadata) {
  const std::string head = std::string("{\"config\":") + model_config_to_json(ModelConfig::cpu()) +
                           R"(,"style_modalities":"pose","normalization":{"text_mean":[0],"text_std":[1],)"
                           R"("mel_mean":[0],"mel_std":[1],"pose_mean":[0],"pose_std":[1]},"training_state":)";
  CheckpointInfo info;
  parse_checkpoint_metadata(head + R"({"steps":3,"epochs":1}})", "ok.zsm", info);
  EXPECT_EQ(info.steps, 3);
  EXPECT_EQ(info.epochs, 1);
  for (const char* state : {R"({"steps":3,"epochs":1e300})", R"({"steps":1e300,"epochs":1})",
                            R"({"steps":3,"epochs":4294967297})", R"({"steps":-1,"epochs":1})"}) {
    const std::string msg = message_of([&] { parse_checkpoint_metadata(head + state + "}", "bad.zsm", info); });
    EXPECT_NE(msg.find("bad.zsm"), std::string::npos) << state << ": " << msg;
    EXPECT_NE(msg.find("steps and epochs must be non-negative integers"), std::string::npos) << state << ": " << msg;
  }
}

}  // namespace
}  // namespace zsm
