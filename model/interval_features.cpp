#include "model/interval_features.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "pose/pats_skeleton.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {

namespace {

Array2D<float> slice_rows(const Array2D<float>& a, std::size_t first, std::size_t count) {
  Array2D<float> out(count, a.cols);
  std::copy(a.row(first), a.row(first) + count * a.cols, out.values.begin());
  return out;
}

struct Moments {
  std::vector<double> sum, sum_sq;
  double n = 0;
  explicit Moments(std::size_t cols) : sum(cols, 0.0), sum_sq(cols, 0.0) {}
  void add_rows(const float* data, std::size_t rows, std::size_t cols) {
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const double v = data[r * cols + c];
        sum[c] += v;
        sum_sq[c] += v * v;
      }
    n += static_cast<double>(rows);
  }
  void finish(std::vector<float>& mean, std::vector<float>& stddev) const {
    mean.assign(sum.size(), 0.f);
    stddev.assign(sum.size(), 1.f);
    if (n <= 0) return;
    for (std::size_t c = 0; c < sum.size(); ++c) {
      const double m = sum[c] / n;
      const double var = std::max(0.0, sum_sq[c] / n - m * m);
      mean[c] = static_cast<float>(m);
      stddev[c] = static_cast<float>(std::max(std::sqrt(var), 1e-4));  // constant columns stay finite
    }
  }
};

void normalize_columns(Array2D<float>& a, const std::vector<float>& mean, const std::vector<float>& stddev) {
  const std::size_t period = mean.size();
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    const std::size_t c = (i % a.cols) % period;
    a.values[i] = kFeatureStd * (a.values[i] - mean[c]) / stddev[c];
  }
}

}  // namespace

IntervalFeatures slice_frames(const IntervalFeatures& f, std::size_t first, std::size_t count) {
  IntervalFeatures out;
  out.interval_id = f.interval_id;
  out.speaker = f.speaker;
  out.split = f.split;
  out.path = f.path;
  out.text = slice_rows(f.text, first, count);
  out.mel = slice_rows(f.mel, first, count);
  out.pose = slice_rows(f.pose, first, count);
  return out;
}

IntervalFeatures extract_interval_features(const PatsInterval& interval, const ModelConfig& config,
                                           const std::string& path) {
  // Every use of the model reads all three (training, style vectors, synthesis). The raw ingest
  // records why it wrote none ("<key>:absent"), which says what to give it.
  const auto missing = [&](const char* key, const std::string& what) {
    const auto why = interval.attributes.find(std::string(key) + ":absent");
    return InputError(path, "missing key " + std::string(key) + (why == interval.attributes.end() ? "" : " (" + why->second + ")") +
                                ", which the model reads: " + what);
  };
  if (!interval.pose_normalize) throw missing("pose/normalize", "the gestures (the OpenPose keypoints of a raw speaker folder)");
  if (!interval.log_mel_400) throw missing("audio/log_mel_400", "the speech (the audio track of a raw speaker folder's video)");
  if (!interval.text_bert)
    throw missing("text/bert", "the words (in a raw speaker folder: <stem>.words.json or .words.csv, with <stem>.bert.npy, "
                               ".tokens.npy and .word_pieces.csv beside each video)");
  const auto& pose = *interval.pose_normalize;
  const auto& mel = *interval.log_mel_400;
  const auto& bert = *interval.text_bert;
  const std::size_t frames = std::min(pose.rows, bert.rows);
  if (pose.cols != static_cast<std::size_t>(kPatsPoseColumns))
    throw InputError(path, "pose/normalize has " + std::to_string(pose.cols) + " columns, expected 104");
  if (bert.cols != static_cast<std::size_t>(config.text_dim))
    throw InputError(path, "text/bert has " + std::to_string(bert.cols) + " columns, the config expects " +
                               std::to_string(config.text_dim));
  if (mel.cols != static_cast<std::size_t>(config.mel_bins))
    throw InputError(path, "audio/log_mel_400 has " + std::to_string(mel.cols) + " bins, the config expects " +
                               std::to_string(config.mel_bins));
  if (mel.rows == 0) throw InputError(path, "audio/log_mel_400 is empty");
  // Ingest refused NaN and infinities in these keys, but a file can change after ingest (or a
  // --corpus-root can point at other copies): checked again, so a damaged value fails the interval
  // here, named, instead of turning styles, banks and poses into NaN.
  const auto require_finite = [&](const auto& a, const char* key) {
    std::size_t first = 0;
    if (const std::size_t n = count_non_finite(a.values.data(), a.values.size(), &first); n > 0)
      throw InputError(path, non_finite_problem(key, n, first, a.cols));
  };
  require_finite(pose, "pose/normalize");
  require_finite(mel, "audio/log_mel_400");
  require_finite(bert, "text/bert");

  IntervalFeatures out;
  out.path = path;
  const std::size_t joints = config.joints.size();
  out.pose = Array2D<float>(frames, 2 * joints);
  for (std::size_t t = 0; t < frames; ++t)
    for (std::size_t j = 0; j < joints; ++j) {
      out.pose.at(t, j) = static_cast<float>(pose.at(t, pats_x_column(config.joints[j])));
      out.pose.at(t, joints + j) = static_cast<float>(pose.at(t, pats_y_column(config.joints[j])));
    }
  out.text = Array2D<float>(frames, bert.cols);
  std::copy(bert.values.begin(), bert.values.begin() + static_cast<std::ptrdiff_t>(frames * bert.cols),
            out.text.values.begin());

  const std::size_t window = static_cast<std::size_t>(config.mel_window_frames);
  const std::size_t bins = mel.cols;
  out.mel = Array2D<float>(frames, window * bins);
  for (std::size_t t = 0; t < frames; ++t) {
    // First mel frame at or after t / 15 s (time alignment, not an integer ratio).
    const double start = std::ceil(static_cast<double>(t) * kLogMel400FramesPerSecond / kPatsFps - 1e-9);
    for (std::size_t k = 0; k < window; ++k) {
      const std::size_t m = std::min(mel.rows - 1, static_cast<std::size_t>(start) + k);
      std::copy(mel.row(m), mel.row(m) + bins, out.mel.row(t) + k * bins);
    }
  }
  return out;
}

IntervalFeatures load_interval_features(const std::string& path, const ModelConfig& config) {
  const PatsInterval interval =
      read_pats_interval(path, {pats_key::kPoseNormalize, pats_key::kLogMel400, pats_key::kTextBert});
  return extract_interval_features(interval, config, path);
}

FeatureStats compute_feature_stats(const std::vector<IntervalFeatures>& intervals, int mel_bins) {
  if (intervals.empty()) throw Error("no training intervals to compute normalisation statistics from");
  const std::size_t bins = static_cast<std::size_t>(mel_bins);
  Moments text(intervals.front().text.cols), mel(bins), pose(intervals.front().pose.cols);
  for (const auto& f : intervals) {
    text.add_rows(f.text.values.data(), f.text.rows, f.text.cols);
    mel.add_rows(f.mel.values.data(), f.mel.values.size() / bins, bins);
    pose.add_rows(f.pose.values.data(), f.pose.rows, f.pose.cols);
  }
  FeatureStats s;
  text.finish(s.text_mean, s.text_std);
  mel.finish(s.mel_mean, s.mel_std);
  pose.finish(s.pose_mean, s.pose_std);
  return s;
}

void normalize_features(IntervalFeatures& f, const FeatureStats& s) {
  normalize_columns(f.text, s.text_mean, s.text_std);
  normalize_columns(f.mel, s.mel_mean, s.mel_std);
  normalize_columns(f.pose, s.pose_mean, s.pose_std);
}

Array2D<float> denormalize_pose(const Array2D<float>& pose, const FeatureStats& s) {
  Array2D<float> out = pose;
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    const std::size_t c = i % out.cols;
    out.values[i] = out.values[i] / kFeatureStd * s.pose_std[c] + s.pose_mean[c];
  }
  return out;
}

}  // namespace zsm
