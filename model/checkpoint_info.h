#pragma once
// A ZS-MSTM checkpoint is one file:
//   "ZSMSTM-CHECKPOINT\n" | u32 format version | u64 n | n bytes metadata JSON | u64 m |
//   m bytes torch archive of the weights | u64 k | k bytes torch archive of the optimiser state (for
//   --resume) | 32 hex chars: content hash, XXH3-128 of metadata + weights | 32 hex chars: file
//   checksum, XXH3-128 of metadata + weights + optimiser state.
// The content hash names the model (equal weights and metadata, equal hash; libtorch writes the
// Adam state keyed by memory addresses, so that part is checked but not part of the model's name).
// The metadata holds the config, the joint subset, the style modalities, the normalisation
// statistics, the training manifest (db, speakers, segment counts, seed, epochs) and the training
// state. The content hash is what every later output (style bank, synthesis, evaluation) names.
// Torch-free: reading the metadata does not need libtorch.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"
#include "model/style_modalities.h"

namespace zsm {

inline constexpr std::uint32_t kCheckpointFormatVersion = 2;  // 2: optimiser state apart from the weights

struct CheckpointInfo {
  std::string path;
  std::string content_hash;  // XXH3-128 hex over metadata + weights, verified on reading (with the file checksum)
  ModelConfig config;
  std::vector<int> joints;   // = config.joints
  StyleModalities style_modalities;
  FeatureStats stats;
  std::string metadata_json;  // the whole metadata object (manifest, training state, ...)
  std::int64_t steps = 0;     // training steps done
  int epochs = 0;             // epochs done
  std::optional<std::uint64_t> seed;  // the training seed (training_state), when it is an unsigned integer
};

// Reads and verifies a checkpoint (InputError naming the file: missing, not a checkpoint, other
// format version, truncated, content hash mismatch, bad metadata).
CheckpointInfo read_checkpoint_info(const std::string& path);

// Low level, for model/*.cpp: the raw parts of a verified file, and the writer (tmp + rename).
struct CheckpointFile {
  std::string metadata_json;
  std::string weights;
  std::string optimizer_state;
  std::string content_hash;
};
CheckpointFile read_checkpoint_file(const std::string& path);
// Returns the content hash.
std::string write_checkpoint_file(const std::string& path, const std::string& metadata_json, const std::string& weights,
                                  const std::string& optimizer_state);

// Parses the metadata part (config, joints, modalities, stats, state) into `info`.
void parse_checkpoint_metadata(const std::string& metadata_json, const std::string& path, CheckpointInfo& info);
// JSON of normalisation statistics (object with text_mean, text_std, mel_mean, ...).
std::string feature_stats_to_json(const FeatureStats& stats);

// The speakers a checkpoint was trained on (its metadata manifest's "speakers"): "seen" speakers,
// whose train and dev intervals were its training material. Empty when it names none.
std::set<std::string> training_speakers(const CheckpointInfo& info);

}  // namespace zsm
