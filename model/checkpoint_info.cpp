#include "model/checkpoint_info.h"

#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/json_text.h"

namespace zsm {

namespace {

constexpr char kMagic[] = "ZSMSTM-CHECKPOINT\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::size_t kHashSize = 32;

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
T get(const std::string& in, std::size_t& pos, const std::string& path) {
  if (pos + sizeof(T) > in.size()) throw InputError(path, "checkpoint is truncated (re-copy it or retrain)");
  T value;
  std::memcpy(&value, in.data() + pos, sizeof(T));
  pos += sizeof(T);
  return value;
}

std::string combined_hash(const std::string& metadata, const std::string& weights, const std::string* optimizer = nullptr) {
  std::string all;
  all.reserve(metadata.size() + weights.size() + (optimizer ? optimizer->size() : 0));
  all += metadata;
  all += weights;
  if (optimizer) all += *optimizer;
  return hash_bytes(all.data(), all.size());
}

std::string get_blob(const std::string& data, std::size_t& pos, const std::string& path) {
  const auto size = get<std::uint64_t>(data, pos, path);
  if (size > data.size() || pos + size > data.size()) throw InputError(path, "checkpoint is truncated (re-copy it or retrain)");
  std::string out = data.substr(pos, size);
  pos += size;
  return out;
}

}  // namespace

CheckpointFile read_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read checkpoint (does the file exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  if (data.size() < kMagicSize || data.compare(0, kMagicSize, kMagic) != 0)
    throw InputError(path, "not a ZS-MSTM checkpoint (written by `zsm-pipeline train`)");
  std::size_t pos = kMagicSize;
  const auto version = get<std::uint32_t>(data, pos, path);
  if (version != kCheckpointFormatVersion)
    throw InputError(path, "checkpoint format version " + std::to_string(version) + ", this build reads version " +
                               std::to_string(kCheckpointFormatVersion) + " (retrain with this build)");
  CheckpointFile file;
  file.metadata_json = get_blob(data, pos, path);
  file.weights = get_blob(data, pos, path);
  file.optimizer_state = get_blob(data, pos, path);
  if (pos + 2 * kHashSize != data.size())
    throw InputError(path, "checkpoint is truncated or has trailing bytes (re-copy it or retrain)");
  const std::string stored_hash = data.substr(pos, kHashSize), stored_checksum = data.substr(pos + kHashSize, kHashSize);
  file.content_hash = combined_hash(file.metadata_json, file.weights);
  const std::string checksum = combined_hash(file.metadata_json, file.weights, &file.optimizer_state);
  if (stored_hash != file.content_hash || stored_checksum != checksum)
    throw InputError(path, "checkpoint content hash mismatch (stored " + stored_hash + "/" + stored_checksum + ", computed " +
                               file.content_hash + "/" + checksum + "): the file is corrupted; re-copy it or retrain");
  return file;
}

std::string write_checkpoint_file(const std::string& path, const std::string& metadata_json, const std::string& weights,
                                  const std::string& optimizer_state) {
  std::string out(kMagic, kMagicSize);
  put<std::uint32_t>(out, kCheckpointFormatVersion);
  put<std::uint64_t>(out, metadata_json.size());
  out += metadata_json;
  put<std::uint64_t>(out, weights.size());
  out += weights;
  put<std::uint64_t>(out, optimizer_state.size());
  out += optimizer_state;
  const std::string hash = combined_hash(metadata_json, weights);
  out += hash;
  out += combined_hash(metadata_json, weights, &optimizer_state);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path, "cannot write checkpoint (is the folder writable?)");
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f) throw InputError(path, "cannot write checkpoint (disk full?)");
  }
  std::filesystem::rename(tmp, path);
  return hash;
}

std::string feature_stats_to_json(const FeatureStats& s) {
  nlohmann::ordered_json j;
  j["text_mean"] = s.text_mean;
  j["text_std"] = s.text_std;
  j["mel_mean"] = s.mel_mean;
  j["mel_std"] = s.mel_std;
  j["pose_mean"] = s.pose_mean;
  j["pose_std"] = s.pose_std;
  return json_text(j);
}

void parse_checkpoint_metadata(const std::string& metadata_json, const std::string& path, CheckpointInfo& info) {
  try {
    const auto j = nlohmann::json::parse(metadata_json);
    auto config = j.at("config");
    // Checkpoints written before the fader keys existed were trained with the paper_clamp fader.
    if (config.is_object() && !config.contains("fader_loss")) config["fader_loss"] = "paper_clamp";
    if (config.is_object() && !config.contains("dis_steps")) config["dis_steps"] = 1;
    if (config.is_object() && !config.contains("fader_ridge")) config["fader_ridge"] = 1.0;
    info.config = model_config_from_json(json_text(config), path + " (config in checkpoint)");
    info.joints = info.config.joints;
    info.style_modalities = parse_style_modalities(j.at("style_modalities").get<std::string>());
    const auto& s = j.at("normalization");
    info.stats.text_mean = s.at("text_mean").get<std::vector<float>>();
    info.stats.text_std = s.at("text_std").get<std::vector<float>>();
    info.stats.mel_mean = s.at("mel_mean").get<std::vector<float>>();
    info.stats.mel_std = s.at("mel_std").get<std::vector<float>>();
    info.stats.pose_mean = s.at("pose_mean").get<std::vector<float>>();
    info.stats.pose_std = s.at("pose_std").get<std::vector<float>>();
    // get<>() converts any number, a double out of range undefinedly: integers only.
    const auto& steps = j.at("training_state").at("steps");
    const auto& epochs = j.at("training_state").at("epochs");
    if (!steps.is_number_integer() || !epochs.is_number_integer() || steps.get<std::int64_t>() < 0 ||
        epochs.get<std::int64_t>() < 0 ||
        epochs.get<std::int64_t>() > std::numeric_limits<int>::max())
      throw InputError(path, "checkpoint metadata is invalid: training_state steps and epochs must be non-negative integers");
    info.steps = steps.get<std::int64_t>();
    info.epochs = epochs.get<int>();
    const auto& state = j.at("training_state");
    if (state.contains("seed") && state.at("seed").is_number_unsigned()) info.seed = state.at("seed").get<std::uint64_t>();
    info.metadata_json = metadata_json;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("checkpoint metadata is invalid: ") + e.what());
  }
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
  const CheckpointFile file = read_checkpoint_file(path);
  CheckpointInfo info;
  info.path = path;
  info.content_hash = file.content_hash;
  parse_checkpoint_metadata(file.metadata_json, path, info);
  return info;
}

std::set<std::string> training_speakers(const CheckpointInfo& info) {
  std::set<std::string> out;
  const auto meta = nlohmann::json::parse(info.metadata_json, nullptr, false);
  if (meta.is_discarded() || !meta.is_object() || !meta.contains("manifest")) return out;
  const auto& manifest = meta["manifest"];
  if (!manifest.is_object() || !manifest.contains("speakers") || !manifest["speakers"].is_array()) return out;
  for (const auto& s : manifest["speakers"])
    if (s.is_string()) out.insert(s.get<std::string>());
  return out;
}

}  // namespace zsm
