#include "model/model_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::filesystem::path configs_dir() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "configs";
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ModelConfig, ShippedFilesEqualTheNamedConfigs) {
  // Two sources that can drift apart: the files users copy, and the configs in the code.
  EXPECT_EQ(load_model_config((configs_dir() / "cpu.json").string()), ModelConfig::cpu());
  EXPECT_EQ(load_model_config((configs_dir() / "paper.json").string()), ModelConfig::paper());
}

// configs/paper.json against the numbers the paper states (sections 3.1-3.2; docs/model-spec.md).
TEST(ModelConfig, PaperFileHoldsThePapersNumbers) {
  const ModelConfig p = load_model_config((configs_dir() / "paper.json").string());
  EXPECT_EQ(p.segment_frames, 64);         // "a segment-level of 64 timesteps"
  EXPECT_EQ(p.text_dim, 768);              // BERT embedding size in PATS
  EXPECT_EQ(p.text_proj_dim, 0);           // raw BERT into the content encoder
  EXPECT_EQ(p.joints.size(), 11u);         // "We model 11 joints"
  EXPECT_EQ(p.pose_dim(), 22);
  EXPECT_EQ(p.d_model, 768);
  EXPECT_EQ(p.speech_layers, 12);          // AST: 12 layers, 12 heads, width 768
  EXPECT_EQ(p.speech_heads, 12);
  EXPECT_EQ(p.speech_dim, 768);
  EXPECT_EQ(p.content_heads, 4);           // "Nh equal to four attention heads"
  EXPECT_EQ(p.content_dim(), 768 + 768);   // "datt = dmodel + 768"
  EXPECT_EQ(p.style_lstm_layers, 3);
  EXPECT_EQ(p.style_lstm_hidden, 768);
  EXPECT_EQ(p.decoder_layers, 1);
  EXPECT_EQ(p.decoder_heads, 2);
  EXPECT_EQ(p.batch_size, 24);             // "BS = 24"
  EXPECT_DOUBLE_EQ(p.adam_beta1, 0.95);    // "beta1 = 0.95, beta2 = 0.999"
  EXPECT_DOUBLE_EQ(p.adam_beta2, 0.999);
  EXPECT_DOUBLE_EQ(p.lr, 1e-5);            // "initial learning rate Lr equal to 1e-5"
  EXPECT_EQ(p.warmup_steps, 20000);        // "Wsteps equal to 20,000"
  EXPECT_EQ(p.epochs, 200);                // "Nep = 200"
  EXPECT_DOUBLE_EQ(p.lambda_step, 0.01);   // lambda "linearly incremented by 0.01 after each training step"
  EXPECT_FALSE(p.style_pose_statistics);   // the paper's style encoder and generator, none of our additions
  EXPECT_EQ(p.output_smoothing, 0);
  EXPECT_EQ(p.motion_lags, 0);
}

TEST(ModelConfig, JsonRoundTrip) {
  ModelConfig c = ModelConfig::cpu();
  c.name = "mine";
  c.d_model = 64;
  c.lambda_max = 0.25;
  EXPECT_EQ(model_config_from_json(model_config_to_json(c), "x.json"), c);
}

TEST(ModelConfig, ParseErrorsNameTheFileAndTheKey) {
  testing::TempDir dir;
  const std::string text = read_text(configs_dir() / "cpu.json");
  auto write = [&](const std::string& body) {
    const std::string path = (dir / "c.json").string();
    std::ofstream(path) << body;
    return path;
  };
  auto message = [](const std::string& path) -> std::string {
    try {
      load_model_config(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string missing = text;
  missing.erase(missing.find("  \"d_model\": 128,\n"), std::string("  \"d_model\": 128,\n").size());
  auto path = write(missing);
  EXPECT_NE(message(path).find(path), std::string::npos);
  EXPECT_NE(message(path).find("missing key \"d_model\""), std::string::npos) << message(path);

  std::string wrong = text;
  wrong.replace(wrong.find("\"d_model\": 128"), std::string("\"d_model\": 128").size(), "\"d_model\": \"big\"");
  path = write(wrong);
  EXPECT_NE(message(path).find("key \"d_model\""), std::string::npos) << message(path);

  // Sizes too large for the derived widths (speech_dim + text width) to be computed in int.
  std::string huge = text;
  huge.replace(huge.find("\"speech_dim\": 128"), std::string("\"speech_dim\": 128").size(), "\"speech_dim\": 2147483647");
  path = write(huge);
  EXPECT_NE(message(path).find("speech_dim must be at most"), std::string::npos) << message(path);

  std::string unknown = text;
  unknown.replace(unknown.find("{"), 1, "{\n  \"d_modle\": 3,");
  path = write(unknown);
  EXPECT_NE(message(path).find("unknown key \"d_modle\""), std::string::npos) << message(path);

  path = write("{ not json");
  EXPECT_NE(message(path).find("not valid JSON"), std::string::npos) << message(path);

  std::string bad_heads = text;
  bad_heads.replace(bad_heads.find("\"decoder_heads\": 2"), std::string("\"decoder_heads\": 2").size(), "\"decoder_heads\": 5");
  path = write(bad_heads);
  EXPECT_NE(message(path).find("decoder_heads"), std::string::npos) << message(path);

  EXPECT_NE(message((dir / "absent.json").string()).find("cannot read config"), std::string::npos);

  // A config file to train with trains: "epochs": 0 would write an untrained checkpoint with exit 0.
  std::string untrained = text;
  untrained.replace(untrained.find("\"epochs\": 24"), std::string("\"epochs\": 24").size(), "\"epochs\": 0");
  path = write(untrained);
  EXPECT_NE(message(path).find("epochs must be at least 1"), std::string::npos) << message(path);
  EXPECT_EQ(model_config_from_json(untrained, "checkpoint").epochs, 0);  // a checkpoint's own config still reads
}

// A key added after configs and checkpoints were first written reads, when a file lacks it, as
// what that file's model was trained with; the others stay required.
TEST(ModelConfig, AKeysAddedLaterReadAsWhatOlderFilesMeant) {
  ModelConfig c = ModelConfig::cpu();
  c.motion_loss = 2.5;
  c.motion_orders = 1;
  c.style_pose_statistics = true;
  c.output_smoothing = 3;
  c.motion_lags = 2;
  const auto j = model_config_to_json(c);
  const ModelConfig back = model_config_from_json(j, "new.json");
  EXPECT_EQ(back.motion_loss, 2.5);
  EXPECT_EQ(back.motion_orders, 1);
  EXPECT_TRUE(back.style_pose_statistics);
  EXPECT_EQ(back.output_smoothing, 3);
  EXPECT_EQ(back.motion_lags, 2);
  // `j` without the line of `key` (and the comma that separated it from its neighbour).
  const auto without = [&j](const std::string& key) {
    std::string older = j;
    const auto at = older.find(key);
    EXPECT_NE(at, std::string::npos) << key << " in " << j;
    older.erase(at, key.size());
    const auto after = older.find_first_not_of(" \n", at);
    if (after != std::string::npos && older[after] == ',') older.erase(after, 1);  // a key followed it
    else older.erase(older.rfind(',', at), 1);  // it was the last key
    return older;
  };
  EXPECT_EQ(model_config_from_json(without("\"motion_loss\": 2.5"), "old.json").motion_loss, 0.0);
  EXPECT_EQ(model_config_from_json(without("\"motion_orders\": 1"), "old.json").motion_orders, 2);  // velocity, acceleration
  EXPECT_FALSE(model_config_from_json(without("\"style_pose_statistics\": true"), "old.json").style_pose_statistics);
  EXPECT_EQ(model_config_from_json(without("\"output_smoothing\": 3"), "old.json").output_smoothing, 0);
  EXPECT_EQ(model_config_from_json(without("\"motion_lags\": 2"), "old.json").motion_lags, 0);
  for (const auto& [bad, problem] : {std::pair{std::string("\"motion_loss\": -1"), "motion_loss must be >= 0"},
                                     {std::string("\"motion_orders\": 4"), "motion_orders must be 1, 2 or 3"},
                                     {std::string("\"style_pose_statistics\": 1"), "expected true or false"},
                                     {std::string("\"output_smoothing\": 9"), "output_smoothing must be 0..8 passes"},
                                     {std::string("\"output_smoothing\": -1"), "output_smoothing must be 0..8 passes"},
                                     {std::string("\"motion_lags\": 6"), "motion_lags must be 0 or more, with 2^motion_lags below"},
                                     {std::string("\"motion_lags\": -1"), "motion_lags must be 0 or more"},
                                     {std::string("\"epochs\": -1"), "epochs must be 0 or more"}}) {
    std::string wrong = j;
    const std::string key = bad.substr(0, bad.find(':'));
    const auto at = wrong.find(key);
    ASSERT_NE(at, std::string::npos) << j;
    wrong.replace(at, wrong.find_first_of(",\n", at) - at, bad);
    try {
      model_config_from_json(wrong, "bad.json");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  }
}

// The class of input fuzz/openpose_json_fuzz.cpp found for OpenPose frames: a number past double's
// range makes nlohmann::json throw out_of_range, not parse_error, and it escaped --config's reader
// as a plain exception instead of an InputError naming the file.
TEST(ModelConfig, ANumberPastDoublesRangeIsNotValidJsonNamingTheFile) {
  testing::TempDir dir;
  std::string text = read_text(configs_dir() / "cpu.json");
  const std::string lr = "\"lr\": ";
  text.replace(text.find(lr) + lr.size(), text.find(',', text.find(lr)) - text.find(lr) - lr.size(), "1e999");
  const std::string path = (dir / "huge.json").string();
  std::ofstream(path) << text;
  try {
    load_model_config(path);
    FAIL() << "a config with lr 1e999 loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.problem().find("not valid JSON"), std::string::npos) << e.what();
  }
}

// Found by fuzz/checkpoint_fuzz.cpp (the config inside a checkpoint's metadata): "joints":
// [5.5e47] went through nlohmann's get<std::vector<int>>(), a double-to-int conversion out of range
// (undefined behaviour, UBSan: "5.55556e+47 is outside the range of representable values of type
// 'int'"); an integer past int's range wrapped instead (4294967297 became joint 1).
TEST(ModelConfig, NumbersThatAreNoIntAreRefusedNotConverted) {
  const std::string text = model_config_to_json(ModelConfig::cpu());
  auto message = [&](const std::string& from, const std::string& to) -> std::string {
    std::string edited = text;
    const auto at = edited.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    try {
      model_config_from_json(edited, "cfg.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "cfg.json");
      return e.problem();
    }
    return "";
  };
  EXPECT_NE(message("\"joints\": [\n    1,", "\"joints\": [\n    5.5e47,").find("key \"joints\""), std::string::npos);
  EXPECT_NE(message("\"joints\": [\n    1,", "\"joints\": [\n    4294967297,").find("key \"joints\""), std::string::npos);
  EXPECT_NE(message("\"segment_frames\": 64", "\"segment_frames\": 4294967298").find("key \"segment_frames\""),
            std::string::npos);
  EXPECT_NE(message("\"segment_frames\": 64", "\"segment_frames\": 6.4e1").find("key \"segment_frames\""),
            std::string::npos);
  EXPECT_EQ(message("\"segment_frames\": 64", "\"segment_frames\": 32"), "");
}

}  // namespace
}  // namespace zsm
