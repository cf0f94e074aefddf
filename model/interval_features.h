#pragma once
// The model's per-frame inputs of one interval (or of one segment: the same type, fewer frames),
// as plain buffers: text/bert rows, the log-mel window of each pose frame, and the joint subset of
// pose/normalize (x of each joint, then y). Torch-free.
#include <cstddef>
#include <string>
#include <vector>

#include "model/model_config.h"
#include "core/array2d.h"
#include "core/pats_interval.h"

namespace zsm {

inline constexpr double kLogMel400FramesPerSecond = 100.0;  // hop 160 at 16 kHz

struct IntervalFeatures {
  std::string interval_id, speaker, split, path;
  Array2D<float> text;  // (T, text_dim)
  Array2D<float> mel;   // (T, mel_window_frames * mel_bins): frame t's mel window, frame-major
  Array2D<float> pose;  // (T, 2 * joints)
  std::size_t frames() const { return pose.rows; }
};

// Frames of `features` [first, first + count).
IntervalFeatures slice_frames(const IntervalFeatures& features, std::size_t first, std::size_t count);

// From a PATS interval: needs pose/normalize, audio/log_mel_400 and text/bert (InputError naming
// `path` and the missing key otherwise). Pose frame t takes the mel frames from the first one at or
// after t/15 s, mel_window_frames of them (the last mel frame repeated past the end).
IntervalFeatures extract_interval_features(const PatsInterval& interval, const ModelConfig& config,
                                           const std::string& path);
// Reads the needed keys of one h5 file and extracts.
IntervalFeatures load_interval_features(const std::string& path, const ModelConfig& config);

// Per-column statistics of the three inputs over a set of intervals (the training split); mel
// statistics are per bin, shared by the frames of a window. z-normalisation maps to mean 0,
// std kFeatureStd (0.5, as in the paper).
inline constexpr float kFeatureStd = 0.5f;
struct FeatureStats {
  std::vector<float> text_mean, text_std, mel_mean, mel_std, pose_mean, pose_std;
};
FeatureStats compute_feature_stats(const std::vector<IntervalFeatures>& intervals, int mel_bins);
void normalize_features(IntervalFeatures& features, const FeatureStats& stats);
// (T, 2J) normalised pose -> pose/normalize units.
Array2D<float> denormalize_pose(const Array2D<float>& pose, const FeatureStats& stats);

}  // namespace zsm
