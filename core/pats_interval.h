#pragma once
// One PATS interval file (processed/<speaker>/<interval_id>.h5) in memory.
// Keys and conventions: ../shared/docs/pats-format.md. Each modality is optional because real
// PATS files lack some keys (many `bee` files have no text/bert).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm {

inline constexpr int kPatsJoints = 52;          // pose/* have 2 * 52 columns: all x, then all y
inline constexpr int kPatsPoseColumns = 2 * kPatsJoints;
inline constexpr double kPatsFps = 15.0;
inline constexpr int kBertDim = 768;
inline constexpr int kLogMel400Bins = 64;
inline constexpr int kLogMel512Bins = 128;

// HDF5 dataset names.
namespace pats_key {
inline constexpr const char* kPoseData = "pose/data";
inline constexpr const char* kPoseNormalize = "pose/normalize";
inline constexpr const char* kPoseConfidence = "pose/confidence";
inline constexpr const char* kLogMel400 = "audio/log_mel_400";
inline constexpr const char* kLogMel512 = "audio/log_mel_512";
inline constexpr const char* kSilence = "audio/silence";
inline constexpr const char* kTextBert = "text/bert";
inline constexpr const char* kTextTokens = "text/tokens";
inline constexpr const char* kTextW2v = "text/w2v";
}  // namespace pats_key

struct PatsInterval {
  std::optional<Array2D<double>> pose_data;        // (T, 104)
  std::optional<Array2D<double>> pose_normalize;   // (T, 104)
  std::optional<Array2D<double>> pose_confidence;  // (T, 104)
  std::optional<Array2D<float>> log_mel_400;       // (~100/s, 64)
  std::optional<Array2D<float>> log_mel_512;       // (~sr/512 per s, 128)
  std::optional<std::vector<std::int64_t>> silence;
  std::optional<Array2D<float>> text_bert;            // (T, 768)
  std::optional<std::vector<std::int64_t>> text_tokens;  // (T,)
  std::optional<Array2D<double>> text_w2v;            // (T, 300)
  // Attributes on the file's root group, as strings ("generator", "text/bert:note", ...; scalar numbers
  // in decimal, as h5py writes Python ints and floats).
  std::map<std::string, std::string> attributes;

  // Number of pose frames T (0 when the interval has no pose).
  std::size_t frames() const { return pose_data ? pose_data->rows : (pose_normalize ? pose_normalize->rows : 0); }
};

}  // namespace zsm
