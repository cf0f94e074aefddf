#include "storage/pats_validation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "storage/catalog.h"

namespace zsm {
namespace {

template <typename T>
std::size_t non_finite(const T* data, std::size_t count, std::size_t* first) {
  // Fast pass (vectorizes): |x| <= max is false exactly for NaN and +-inf.
  bool any = false;
  for (std::size_t i = 0; i < count; ++i) any |= !(std::abs(data[i]) <= std::numeric_limits<T>::max());
  if (!any) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(data[i])) {
      if (n == 0 && first) *first = i;
      ++n;
    }
  }
  return n;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

// Row count and column count of one key, or nullopt when absent.
struct KeyShape {
  std::size_t rows = 0;
  std::size_t columns = 0;  // 0 for 1-D
};

std::optional<KeyShape> shape_of(const PatsInterval& iv, const std::string& key) {
  const auto two = [](const auto& a) -> std::optional<KeyShape> {
    if (!a) return std::nullopt;
    return KeyShape{a->rows, a->cols};
  };
  const auto one = [](const auto& v) -> std::optional<KeyShape> {
    if (!v) return std::nullopt;
    return KeyShape{v->size(), 0};
  };
  if (key == pats_key::kPoseData) return two(iv.pose_data);
  if (key == pats_key::kPoseNormalize) return two(iv.pose_normalize);
  if (key == pats_key::kPoseConfidence) return two(iv.pose_confidence);
  if (key == pats_key::kLogMel400) return two(iv.log_mel_400);
  if (key == pats_key::kLogMel512) return two(iv.log_mel_512);
  if (key == pats_key::kSilence) return one(iv.silence);
  if (key == pats_key::kTextBert) return two(iv.text_bert);
  if (key == pats_key::kTextTokens) return one(iv.text_tokens);
  if (key == pats_key::kTextW2v) return two(iv.text_w2v);
  return std::nullopt;
}

template <typename T>
void check_finite(const std::optional<Array2D<T>>& a, const char* key, std::vector<std::string>& problems) {
  if (!a || a->values.empty()) return;
  std::size_t first = 0;
  const std::size_t n = count_non_finite(a->values.data(), a->values.size(), &first);
  if (n == 0) return;
  std::ostringstream s;
  s << key << " has " << n << " NaN or infinite value" << (n == 1 ? "" : "s") << " (first at row "
    << first / a->cols << ", column " << first % a->cols << ")";
  problems.push_back(s.str());
}

}  // namespace

std::size_t count_non_finite(const float* data, std::size_t count, std::size_t* first) {
  return non_finite(data, count, first);
}
std::size_t count_non_finite(const double* data, std::size_t count, std::size_t* first) {
  return non_finite(data, count, first);
}

std::string PatsValidation::reason() const {
  std::string out;
  for (std::size_t i = 0; i < problems.size(); ++i) out += (i ? "; " : "") + problems[i];
  return out;
}

PatsValidation validate_pats_interval(const PatsInterval& iv, std::optional<double> csv_seconds) {
  PatsValidation v;
  v.frames = iv.pose_data ? iv.pose_data->rows : 0;
  const double pose_seconds = static_cast<double>(v.frames) / kPatsFps;
  bool lengths_checkable = iv.pose_data.has_value();

  for (const auto& rule : kPatsKeyRules) {
    const auto shape = shape_of(iv, rule.key);
    if (!shape) {
      if (rule.required) v.problems.push_back(std::string("missing key ") + rule.key);
      else v.notes.push_back(std::string("missing key ") + rule.key);
      continue;
    }
    if (shape->columns != rule.columns && rule.columns != 0) {
      v.problems.push_back(std::string(rule.key) + " has " + std::to_string(shape->columns) + " columns, expected " +
                           std::to_string(rule.columns));
      if (std::string(rule.key) == pats_key::kPoseData) lengths_checkable = false;
      continue;
    }
    if (!lengths_checkable || v.frames == 0) continue;
    const double rows = static_cast<double>(shape->rows);
    switch (rule.rows) {
      case PatsRows::kAny:
        break;
      case PatsRows::kPoseFrames:
        if (shape->rows != v.frames)
          v.problems.push_back(std::string(rule.key) + " has " + std::to_string(shape->rows) + " rows but pose/data has " +
                               std::to_string(v.frames) + " frames");
        break;
      case PatsRows::kMel400Rate: {
        const double seconds = rows / kMel400FramesPerSecond;
        if (std::abs(seconds - pose_seconds) > kAudioToleranceSeconds)
          v.problems.push_back(std::string(rule.key) + " covers " + seconds_text(seconds) + " (" +
                               std::to_string(shape->rows) + " frames at 100/s) but the pose covers " +
                               seconds_text(pose_seconds) + " (" + std::to_string(v.frames) + " frames at 15/s)");
        break;
      }
      case PatsRows::kMel512Rates: {
        const double lo_rate = kMinNativeSampleRate / 512.0, hi_rate = kMaxNativeSampleRate / 512.0;
        const double lo = (pose_seconds - kAudioToleranceSeconds) * lo_rate;
        const double hi = (pose_seconds + kAudioToleranceSeconds) * hi_rate;
        if (rows < lo || rows > hi) {
          std::ostringstream s;
          s << rule.key << " has " << shape->rows << " frames, but " << seconds_text(pose_seconds)
            << " of pose at any sample rate from 8 to 48 kHz (hop 512) needs " << static_cast<long>(std::ceil(lo))
            << " to " << static_cast<long>(std::floor(hi));
          v.problems.push_back(s.str());
        }
        break;
      }
    }
  }

  if (iv.pose_data && v.frames == 0) v.problems.push_back("empty interval: pose/data has 0 frames");
  else if (iv.pose_data && v.frames < kSegmentFrames)
    v.problems.push_back("only " + std::to_string(v.frames) + " frames, fewer than one " +
                         std::to_string(kSegmentFrames) + "-frame segment (" + seconds_text(kSegmentFrames / kPatsFps) + ")");
  if (csv_seconds && lengths_checkable && v.frames > 0 && std::abs(*csv_seconds - pose_seconds) > kCsvToleranceSeconds)
    v.problems.push_back("the CSV row lasts " + seconds_text(*csv_seconds) + " but pose/data covers " +
                         seconds_text(pose_seconds) + " (" + std::to_string(v.frames) + " frames at 15/s)");

  check_finite(iv.pose_data, pats_key::kPoseData, v.problems);
  check_finite(iv.pose_normalize, pats_key::kPoseNormalize, v.problems);
  check_finite(iv.pose_confidence, pats_key::kPoseConfidence, v.problems);
  check_finite(iv.log_mel_400, pats_key::kLogMel400, v.problems);
  check_finite(iv.log_mel_512, pats_key::kLogMel512, v.problems);
  check_finite(iv.text_bert, pats_key::kTextBert, v.problems);
  check_finite(iv.text_w2v, pats_key::kTextW2v, v.problems);

  v.has_pose = iv.pose_data.has_value() && iv.pose_normalize.has_value();
  v.has_log_mel_400 = iv.log_mel_400.has_value();
  v.has_log_mel_512 = iv.log_mel_512.has_value();
  v.has_bert = iv.text_bert.has_value();
  v.has_tokens = iv.text_tokens.has_value();
  return v;
}

}  // namespace zsm
