#include "model/model_config.h"

#include <algorithm>
#include <climits>
#include <fstream>
#include <functional>
#include <map>
#include <utility>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"
#include "pose/pats_skeleton.h"

namespace zsm {

namespace {

using Json = nlohmann::ordered_json;

// A JSON integer that fits in int. nlohmann's get<int>() converts any number: a double out of
// int's range is undefined behaviour (found by fuzz/checkpoint_fuzz.cpp: "joints": [5.5e47]), a
// large integer wraps (4294967297 would become joint 1).
bool is_int(const Json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX);
  if (!j.is_number_integer()) return false;
  const auto v = j.get<std::int64_t>();
  return v >= INT_MIN && v <= INT_MAX;
}

// One table of (key, accessor) drives writing, reading and comparing, so a new setting is one line.
struct Field {
  const char* key;
  std::function<Json(const ModelConfig&)> get;
  std::function<void(ModelConfig&, const Json&, const std::string&)> set;
  // Keys added after configs and checkpoints were first written: the value a file without the key
  // meant (what its model was trained with). Null for the keys every file must have.
  Json absent_means = nullptr;
};

template <typename T>
Field field(const char* key, T ModelConfig::*member) {
  return Field{key, [member](const ModelConfig& c) { return Json(c.*member); },
               [member, key](ModelConfig& c, const Json& j, const std::string& origin) {
                 try {
                   if constexpr (std::is_same_v<T, int>) {
                     if (!is_int(j)) throw std::runtime_error("expected an integer (of at most 2147483647)");
                   } else if constexpr (std::is_same_v<T, double>) {
                     if (!j.is_number()) throw std::runtime_error("expected a number");
                   } else if constexpr (std::is_same_v<T, bool>) {
                     if (!j.is_boolean()) throw std::runtime_error("expected true or false");
                   } else if constexpr (std::is_same_v<T, std::string>) {
                     if (!j.is_string()) throw std::runtime_error("expected a string");
                   } else {
                     if (!j.is_array() || !std::all_of(j.begin(), j.end(), is_int))
                       throw std::runtime_error("expected an array of joint numbers");
                   }
                   c.*member = j.get<T>();
                 } catch (const std::exception& e) {
                   throw InputError(origin, std::string("key \"") + key + "\": " + e.what() + ", got " + j.dump());
                 }
               }};
}

template <typename T>
Field added_field(const char* key, T ModelConfig::*member, const T& absent_means) {
  Field f = field(key, member);
  f.absent_means = Json(absent_means);
  return f;
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      field("name", &ModelConfig::name),
      field("segment_frames", &ModelConfig::segment_frames),
      field("text_dim", &ModelConfig::text_dim),
      field("mel_bins", &ModelConfig::mel_bins),
      field("mel_window_frames", &ModelConfig::mel_window_frames),
      field("joints", &ModelConfig::joints),
      field("speech_dim", &ModelConfig::speech_dim),
      field("speech_layers", &ModelConfig::speech_layers),
      field("speech_heads", &ModelConfig::speech_heads),
      field("speech_ff_dim", &ModelConfig::speech_ff_dim),
      field("speech_freq_patch", &ModelConfig::speech_freq_patch),
      field("text_proj_dim", &ModelConfig::text_proj_dim),
      field("content_heads", &ModelConfig::content_heads),
      field("style_lstm_layers", &ModelConfig::style_lstm_layers),
      field("style_lstm_hidden", &ModelConfig::style_lstm_hidden),
      field("style_heads", &ModelConfig::style_heads),
      field("d_model", &ModelConfig::d_model),
      field("decoder_layers", &ModelConfig::decoder_layers),
      field("decoder_heads", &ModelConfig::decoder_heads),
      field("decoder_ff_dim", &ModelConfig::decoder_ff_dim),
      field("dis_hidden", &ModelConfig::dis_hidden),
      field("dropout", &ModelConfig::dropout),
      field("batch_size", &ModelConfig::batch_size),
      field("epochs", &ModelConfig::epochs),
      field("train_hop", &ModelConfig::train_hop),
      field("lr", &ModelConfig::lr),
      field("warmup_steps", &ModelConfig::warmup_steps),
      field("adam_beta1", &ModelConfig::adam_beta1),
      field("adam_beta2", &ModelConfig::adam_beta2),
      field("dis_lr", &ModelConfig::dis_lr),
      field("lambda_step", &ModelConfig::lambda_step),
      field("lambda_max", &ModelConfig::lambda_max),
      field("fader_loss", &ModelConfig::fader_loss),
      field("dis_steps", &ModelConfig::dis_steps),
      field("fader_ridge", &ModelConfig::fader_ridge),
      field("grad_clip", &ModelConfig::grad_clip),
      field("rec_loss", &ModelConfig::rec_loss),
      added_field("motion_loss", &ModelConfig::motion_loss, 0.0),
      added_field("motion_orders", &ModelConfig::motion_orders, 2),
      added_field("motion_lags", &ModelConfig::motion_lags, 0),
      added_field("style_pose_statistics", &ModelConfig::style_pose_statistics, false),
      added_field("output_smoothing", &ModelConfig::output_smoothing, 0),
  };
  return table;
}

Json to_json(const ModelConfig& c) {
  Json j = Json::object();
  for (const auto& f : fields()) j[f.key] = f.get(c);
  return j;
}

}  // namespace

void ModelConfig::validate(const std::string& origin) const {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError(origin, "config \"" + name + "\": " + what);
  };
  // Sizes first, so that the sums and products below (d_att, style width) cannot overflow int.
  constexpr int kMaxSize = 1 << 20;
  for (const auto& [key, v] : {std::pair{"segment_frames", segment_frames}, {"text_dim", text_dim}, {"mel_bins", mel_bins},
                               {"mel_window_frames", mel_window_frames}, {"speech_dim", speech_dim},
                               {"speech_ff_dim", speech_ff_dim}, {"text_proj_dim", text_proj_dim},
                               {"style_lstm_hidden", style_lstm_hidden}, {"d_model", d_model}, {"decoder_ff_dim", decoder_ff_dim},
                               {"dis_hidden", dis_hidden}, {"batch_size", batch_size}, {"train_hop", train_hop},
                               {"speech_layers", speech_layers}, {"style_lstm_layers", style_lstm_layers},
                               {"decoder_layers", decoder_layers}})
    require(v <= kMaxSize, std::string(key) + " must be at most " + std::to_string(kMaxSize));
  require(segment_frames > 1, "segment_frames must be > 1");
  require(text_dim > 0 && mel_bins > 0 && mel_window_frames > 0, "text_dim, mel_bins, mel_window_frames must be > 0");
  require(!joints.empty(), "joints must list at least one joint");
  for (int j : joints) require(j > 0 && j < kPatsSkeletonJoints, "joint " + std::to_string(j) + " is not a PATS joint 1..51");
  require(speech_freq_patch > 0 && mel_bins % speech_freq_patch == 0, "speech_freq_patch must divide mel_bins");
  require(speech_heads > 0 && speech_dim % speech_heads == 0, "speech_heads must divide speech_dim");
  require(speech_layers > 0, "speech_layers must be > 0");
  require(content_heads > 0 && content_dim() % content_heads == 0,
          "content_heads must divide speech_dim + text width (" + std::to_string(content_dim()) + ")");
  require(style_heads > 0 && content_dim() % style_heads == 0, "style_heads must divide speech_dim + text width");
  require(style_lstm_layers > 0 && style_lstm_hidden > 0, "style_lstm_layers and style_lstm_hidden must be > 0");
  require(decoder_heads > 0 && d_model % decoder_heads == 0, "decoder_heads must divide d_model");
  require(decoder_layers > 0, "decoder_layers must be > 0");
  require(batch_size > 0 && train_hop > 0, "batch_size and train_hop must be > 0");
  require(epochs >= 0, "epochs must be 0 or more");
  require(lr > 0 && dis_lr > 0, "lr and dis_lr must be > 0");
  require(rec_loss == "l1" || rec_loss == "smooth_l1", "rec_loss must be l1 or smooth_l1");
  require(fader_loss == "confusion" || fader_loss == "linear" || fader_loss == "paper_clamp",
          "fader_loss must be confusion, linear or paper_clamp");
  require(dis_steps > 0, "dis_steps must be > 0");
  require(fader_ridge > 0, "fader_ridge must be > 0");
  require(lambda_step >= 0 && lambda_max >= 0, "lambda_step and lambda_max must be >= 0");
  require(motion_loss >= 0, "motion_loss must be >= 0");
  require(motion_orders >= 1 && motion_orders <= 3, "motion_orders must be 1, 2 or 3");
  require(motion_lags >= 0 && motion_lags < 31 && (1 << motion_lags) < segment_frames,
          "motion_lags must be 0 or more, with 2^motion_lags below segment_frames");
  require(output_smoothing >= 0 && output_smoothing <= 8, "output_smoothing must be 0..8 passes");
  require(dropout >= 0 && dropout < 1, "dropout must be in [0, 1)");
}

ModelConfig ModelConfig::cpu() {
  ModelConfig c;
  c.name = "cpu";
  c.joints = default_model_joints();
  c.motion_loss = 1.0;  // our addition (model/README.md "Motion")
  c.lambda_max = 1.0;   // with the motion loss, 0.5 left the fader probe at 0.22 (model/README.md "Fader")
  c.style_pose_statistics = true;  // our addition (model/README.md "Style statistics")
  // Chosen together on the validation corpus (model/README.md "Motion", "Output smoothing"): the
  // motion loss's lag terms, one smoothing pass, and the ridge that keeps the fader's probe down
  // with the smoothing at every seed tried.
  c.motion_lags = 3;
  c.output_smoothing = 1;
  c.fader_ridge = 0.3;
  return c;
}

ModelConfig ModelConfig::paper() {
  ModelConfig c;
  c.name = "paper";
  c.joints = default_model_joints();
  c.speech_dim = 768;
  c.speech_layers = 12;
  c.speech_heads = 12;
  c.speech_ff_dim = 3072;
  c.speech_freq_patch = 16;
  c.text_proj_dim = 0;
  c.content_heads = 4;
  c.style_lstm_layers = 3;
  c.style_lstm_hidden = 768;
  c.style_heads = 4;
  c.d_model = 768;
  c.decoder_layers = 1;
  c.decoder_heads = 2;
  c.decoder_ff_dim = 3072;
  c.dis_hidden = 768;
  c.dropout = 0.1;
  c.batch_size = 24;
  c.epochs = 200;
  c.train_hop = 5;
  c.lr = 1e-5;
  c.warmup_steps = 20000;
  c.dis_lr = 1e-5;
  c.lambda_max = 1.0;
  c.motion_loss = 0.0;  // the paper's losses only: reconstruction and the fader
  return c;
}

bool operator==(const ModelConfig& a, const ModelConfig& b) { return to_json(a) == to_json(b); }

std::vector<std::string> model_config_differences(const ModelConfig& a, const ModelConfig& b) {
  std::vector<std::string> out;
  for (const auto& f : fields()) {
    const Json x = f.get(a), y = f.get(b);
    if (x != y) out.push_back(std::string(f.key) + ": " + x.dump() + " vs " + y.dump());
  }
  return out;
}

std::string model_config_to_json(const ModelConfig& config) { return to_json(config).dump(2) + "\n"; }

ModelConfig model_config_from_json(const std::string& json_text, const std::string& origin) {
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number past double's range (1e999)
    throw InputError(origin, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(origin, "expected a JSON object of config keys");
  std::set<std::string> known;
  ModelConfig c;
  for (const auto& f : fields()) {
    known.insert(f.key);
    auto it = j.find(f.key);
    if (it == j.end()) {
      if (f.absent_means.is_null())
        throw InputError(origin, std::string("missing key \"") + f.key + "\" (copy configs/cpu.json and edit it)");
      f.set(c, f.absent_means, origin);
      continue;
    }
    f.set(c, *it, origin);
  }
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) throw InputError(origin, "unknown key \"" + it.key() + "\"");
  c.validate(origin);
  return c;
}

ModelConfig load_model_config(const std::string& name_or_path) {
  if (name_or_path == "cpu") return ModelConfig::cpu();
  if (name_or_path == "paper") return ModelConfig::paper();
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) throw InputError(name_or_path, "cannot read config file (use cpu, paper or a JSON file like configs/cpu.json)");
  std::stringstream ss;
  ss << in.rdbuf();
  ModelConfig c = model_config_from_json(ss.str(), name_or_path);
  // A config to train with trains (a checkpoint's own config, read by model_config_from_json, may
  // hold the 0 of a run before this check).
  if (c.epochs < 1) throw InputError(name_or_path, "config \"" + c.name + "\": epochs must be at least 1 (as train --epochs)");
  return c;
}

}  // namespace zsm
