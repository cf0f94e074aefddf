#include "storage/pats_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string_view>
#include <type_traits>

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

std::optional<KeyShape> shape_of(const PatsImageFacts& facts, const PatsKeyRule& rule) {
  const auto it = facts.datasets.find(rule.key);
  if (it == facts.datasets.end() || it->second.dims.empty()) return std::nullopt;
  const auto& dims = it->second.dims;
  if (rule.columns == 0) return KeyShape{static_cast<std::size_t>(dims[0]), 0};
  return KeyShape{static_cast<std::size_t>(dims[0]), dims.size() > 1 ? static_cast<std::size_t>(dims[1]) : 0};
}

template <typename T>
void add_facts(PatsImageFacts& facts, const std::optional<Array2D<T>>& a, const char* key) {
  if (!a) return;
  PatsDatasetFacts& f = facts.datasets[key];
  f.dims = {a->rows, a->cols};
  if (a->values.empty()) return;
  if (std::string_view(key) == pats_key::kPoseData)
    for (std::size_t r = 0; r < a->rows; ++r)
      if (std::all_of(a->row(r), a->row(r) + a->cols, [](T v) { return v == T{0}; })) f.zero_rows.push_back(r);
  f.non_finite = count_non_finite(a->values.data(), a->values.size(), &f.first_non_finite);
  if constexpr (std::is_same_v<T, double>) {
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < a->values.size(); ++i) {
      const double m = std::abs(a->values[i]);
      if (m > kFloatMax && std::isfinite(m) && f.beyond_float32++ == 0) f.first_beyond_float32 = i;
    }
  }
}

void add_facts(PatsImageFacts& facts, const std::optional<std::vector<std::int64_t>>& v, const char* key) {
  if (v) facts.datasets[key].dims = {v->size()};
}

}  // namespace

std::string non_finite_problem(const std::string& key, std::size_t count, std::uint64_t first, std::uint64_t columns) {
  const std::uint64_t cols = columns > 0 ? columns : 1;
  return key + " has " + std::to_string(count) + " NaN or infinite value" + (count == 1 ? "" : "s") + " (first at row " +
         std::to_string(first / cols) + ", column " + std::to_string(first % cols) + ")";
}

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
  PatsImageFacts facts;
  add_facts(facts, iv.pose_data, pats_key::kPoseData);
  add_facts(facts, iv.pose_normalize, pats_key::kPoseNormalize);
  add_facts(facts, iv.pose_confidence, pats_key::kPoseConfidence);
  add_facts(facts, iv.log_mel_400, pats_key::kLogMel400);
  add_facts(facts, iv.log_mel_512, pats_key::kLogMel512);
  add_facts(facts, iv.silence, pats_key::kSilence);
  add_facts(facts, iv.text_bert, pats_key::kTextBert);
  add_facts(facts, iv.text_tokens, pats_key::kTextTokens);
  add_facts(facts, iv.text_w2v, pats_key::kTextW2v);
  facts.attributes = iv.attributes;
  return validate_pats_facts(facts, csv_seconds);
}

namespace {

// What probe_pats_image said about `key` when it found the key but could not read it.
std::optional<std::string> unreadable_problem(const PatsImageFacts& facts, const std::string& key) {
  for (const auto& [k, problem] : facts.unreadable)
    if (k == key) return problem;
  return std::nullopt;
}

// What makes a key's values unusable: NaN or infinite values, doubles beyond float32's range (the
// 1-D keys are integers, whose reading already refused what int64 cannot hold).
std::vector<std::string> value_problems(const std::string& key, const PatsDatasetFacts& f) {
  std::vector<std::string> out;
  const std::uint64_t cols = f.dims.size() > 1 && f.dims[1] > 0 ? f.dims[1] : 1;
  if (f.dims.size() < 2) return out;
  if (f.non_finite > 0) out.push_back(non_finite_problem(key, f.non_finite, f.first_non_finite, cols));
  if (f.beyond_float32 > 0) out.push_back(beyond_float32_problem(key, f.beyond_float32, f.first_beyond_float32, cols));
  return out;
}

// The one reason a key the model ignores is left out: columns other than its rule's, or
// value_problems "; "-joined; empty when none.
std::string left_out_reason(const std::string& key, const PatsDatasetFacts& f) {
  for (const auto& rule : kPatsKeyRules)
    if (key == rule.key && rule.columns != 0 && f.dims.size() == 2 && f.dims[1] != rule.columns)
      return key + " has " + std::to_string(f.dims[1]) + " columns, expected " + std::to_string(rule.columns);
  std::string reason;
  for (const auto& p : value_problems(key, f)) reason += (reason.empty() ? "" : "; ") + p;
  return reason;
}

// "missing key K", with why when the file says (the raw ingest writes "<key>:absent" and the video
// it came from).
std::string missing_key_text(const PatsImageFacts& facts, const std::string& key) {
  std::string text = "missing key " + key;
  const auto why = facts.attributes.find(key + ":absent");
  if (why == facts.attributes.end()) return text;
  text += " (absent: " + why->second;
  if (const auto video = facts.attributes.find("source_video"); video != facts.attributes.end()) text += ", in video " + video->second;
  return text + ")";
}

}  // namespace

PatsValidation validate_pats_facts(const PatsImageFacts& given, std::optional<double> csv_seconds) {
  // A key the model never reads whose values it could not use (NaN, beyond float32) is left out, as
  // one that does not read: the interval is still good for everything the model does.
  PatsImageFacts facts = given;
  for (const auto& key : pats_keys_the_model_ignores()) {
    const auto it = facts.datasets.find(key);
    if (it == facts.datasets.end()) continue;
    std::string problem = left_out_reason(key, it->second);
    if (problem.empty()) continue;
    facts.unreadable.emplace_back(key, std::move(problem));
    facts.datasets.erase(it);
  }
  PatsValidation v;
  const auto present = [&](const char* key) { return facts.datasets.count(key) != 0; };
  const auto pose = facts.datasets.find(pats_key::kPoseData);
  v.frames = pose != facts.datasets.end() && !pose->second.dims.empty() ? static_cast<std::size_t>(pose->second.dims[0]) : 0;
  const double pose_seconds = static_cast<double>(v.frames) / kPatsFps;
  bool lengths_checkable = present(pats_key::kPoseData);
  bool required_present = true;
  v.covered_frames = v.frames;
  const auto cover = [&](std::size_t frames) { v.covered_frames = std::min(v.covered_frames, frames); };
  const auto length_note = [&](std::string note) {
    v.notes.push_back(std::move(note));
    ++v.length_notes;
  };
  const auto frames_text = [&] { return "pose/data has " + std::to_string(v.frames) + " frames"; };
  std::vector<std::string> unreadable_notes;  // said last, after the other notes

  for (const auto& rule : kPatsKeyRules) {
    const auto shape = shape_of(facts, rule);
    if (!shape) {
      if (rule.required) {
        v.problems.push_back(missing_key_text(facts, rule.key));
        required_present = false;
      } else if (const auto problem = unreadable_problem(facts, rule.key)) {
        unreadable_notes.push_back(left_out_note(rule.key, *problem));
      } else {
        v.notes.push_back(missing_key_text(facts, rule.key));
      }
      continue;
    }
    if (shape->columns != rule.columns && rule.columns != 0) {
      v.problems.push_back(std::string(rule.key) + " has " + std::to_string(shape->columns) + " columns, expected " +
                           std::to_string(rule.columns));
      if (std::string(rule.key) == pats_key::kPoseData) lengths_checkable = false;
      continue;
    }
    const bool is_text = std::string(rule.key) == pats_key::kTextBert;
    if (is_text) v.text_frames = std::min(shape->rows, v.frames);
    if (!lengths_checkable || v.frames == 0) continue;
    const double rows = static_cast<double>(shape->rows);
    switch (rule.rows) {
      case PatsRows::kAny:
        break;
      case PatsRows::kPoseFrames:
        if (shape->rows != v.frames) {
          if (rule.required) cover(shape->rows);
          length_note(std::string(rule.key) + " has " + std::to_string(shape->rows) + " rows but " + frames_text() +
                      (rule.required ? " (segments only where both cover)"
                                     : (is_text ? " (segments with text only where both cover)" : "")));
        }
        break;
      case PatsRows::kTwoPerFrame: {
        const double tolerance = 2.0 * std::ceil(kAudioToleranceSeconds * kPatsFps);
        if (std::abs(rows - 2.0 * static_cast<double>(v.frames)) > tolerance)
          length_note(std::string(rule.key) + " has " + std::to_string(shape->rows) + " values but " + frames_text() +
                      " (PATS holds 2 per frame: " + std::to_string(2 * v.frames) + ")");
        break;
      }
      case PatsRows::kMel400Rate: {
        if (shape->rows == 0) {  // not "covers only 1 frame" (the tolerance's)
          v.problems.push_back(std::string(rule.key) + " has no rows (no audio)");
          required_present = false;
          break;
        }
        const double seconds = rows / kMel400FramesPerSecond;
        // Frames whose start lies within the mel (by time, within the tolerance).
        cover(static_cast<std::size_t>(std::max(0.0, std::floor((seconds + kAudioToleranceSeconds) * kPatsFps))));
        if (std::abs(seconds - pose_seconds) > kAudioToleranceSeconds)
          length_note(std::string(rule.key) + " covers " + seconds_text(seconds) + " (" + std::to_string(shape->rows) +
                      " frames at 100/s) but the pose covers " + seconds_text(pose_seconds) + " (" +
                      std::to_string(v.frames) + " frames at 15/s)");
        break;
      }
      case PatsRows::kMel512Rates: {
        const double lo_rate = kMinNativeSampleRate / 512.0, hi_rate = kMaxNativeSampleRate / 512.0;
        const double lo = (pose_seconds - kAudioToleranceSeconds) * lo_rate;
        const double hi = (pose_seconds + kAudioToleranceSeconds) * hi_rate;
        if (rows < lo || rows > hi) {
          std::ostringstream s;
          s << rule.key << " has " << shape->rows << " frames, but " << seconds_text(pose_seconds)
            << " of pose at any sample rate from 8 to 192 kHz (hop 512) needs " << static_cast<long>(std::ceil(lo))
            << " to " << static_cast<long>(std::floor(hi));
          length_note(s.str());
        }
        break;
      }
    }
  }

  if (present(pats_key::kPoseData) && v.frames == 0) {
    v.problems.push_back("empty interval: pose/data has 0 frames");
  } else if (present(pats_key::kPoseData) && v.frames < kSegmentFrames) {
    v.problems.push_back("only " + std::to_string(v.frames) + " frames, fewer than one " +
                         std::to_string(kSegmentFrames) + "-frame segment (" + seconds_text(kSegmentFrames / kPatsFps) + ")");
  } else if (required_present && lengths_checkable && v.covered_frames < kSegmentFrames) {
    v.problems.push_back("pose/data, pose/normalize and audio/log_mel_400 together cover only " +
                         std::to_string(v.covered_frames) + " frames, fewer than one " + std::to_string(kSegmentFrames) +
                         "-frame segment");
  }
  if (!required_present || !lengths_checkable) v.covered_frames = 0;
  // Frames without a pose (all-zero pose/data rows: a person not detected, in a gap the raw ingest
  // does not fill): no segment covers them, and some window of a segment's length must be free of them.
  if (pose != facts.datasets.end() && v.covered_frames >= kSegmentFrames && v.problems.empty()) {
    for (const auto r : pose->second.zero_rows)
      if (r < v.covered_frames) v.frames_without_pose.push_back(static_cast<std::size_t>(r));
    if (!v.frames_without_pose.empty()) {
      const std::string count = std::to_string(v.frames_without_pose.size()) + " of " + std::to_string(v.frames) + " frames";
      if (segment_starts(v.covered_frames, 1, v.frames_without_pose).empty())
        v.problems.push_back("pose/data has no pose (all zeros) in " + count + ", and no " + std::to_string(kSegmentFrames) +
                             "-frame stretch without such a frame: no segment to cut");
      else
        v.notes.push_back("pose/data has no pose (all zeros) in " + count + " (a person not detected): no segment covers them");
    }
  }
  if (csv_seconds && lengths_checkable && v.frames > 0 && std::abs(*csv_seconds - pose_seconds) > kCsvToleranceSeconds)
    v.notes.push_back("the CSV row lasts " + seconds_text(*csv_seconds) + " but pose/data covers " + seconds_text(pose_seconds) +
                      " (" + std::to_string(v.frames) + " frames at 15/s): the file's frames are used");

  for (const auto& rule : kPatsKeyRules) {
    const auto it = facts.datasets.find(rule.key);
    if (it == facts.datasets.end()) continue;
    for (auto& problem : value_problems(rule.key, it->second)) v.problems.push_back(std::move(problem));
  }

  v.has_pose = present(pats_key::kPoseData) && present(pats_key::kPoseNormalize);
  v.has_log_mel_400 = present(pats_key::kLogMel400);
  v.has_log_mel_512 = present(pats_key::kLogMel512);
  v.has_bert = present(pats_key::kTextBert);
  v.has_tokens = present(pats_key::kTextTokens);
  v.notes.insert(v.notes.end(), unreadable_notes.begin(), unreadable_notes.end());
  return v;
}

const std::set<std::string>& pats_keys_the_model_ignores() {
  static const std::set<std::string> keys = [] {  // once, not for every interval validated
    std::set<std::string> out;
    for (const auto& rule : kPatsKeyRules)
      if (!rule.required && std::string_view(rule.key) != pats_key::kTextBert) out.insert(rule.key);
    return out;
  }();
  return keys;
}

std::vector<std::pair<std::string, std::string>> leave_out_unusable_keys(PatsInterval& iv) {
  std::vector<std::pair<std::string, std::string>> left_out;
  const auto check = [&](auto& field, const char* key) {
    if (!field) return;
    PatsImageFacts facts;
    add_facts(facts, field, key);
    std::string problem = left_out_reason(key, facts.datasets.at(key));
    if (problem.empty()) return;
    left_out.emplace_back(key, std::move(problem));
    field.reset();
  };
  // The floating-point keys of pats_keys_the_model_ignores(); silence and tokens are integers, whose
  // reading already refuses what they cannot hold.
  check(iv.pose_confidence, pats_key::kPoseConfidence);
  check(iv.log_mel_512, pats_key::kLogMel512);
  check(iv.text_w2v, pats_key::kTextW2v);
  return left_out;
}

std::string left_out_note(const std::string& key, const std::string& problem) { return key + " unreadable, left out: " + problem; }

}  // namespace zsm
