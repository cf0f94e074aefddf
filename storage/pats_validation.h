#pragma once
// What ingest requires of a PATS interval, as one table (kPatsKeyRules), and the check itself: a
// plain function on an interval already in memory, no HDF5 or SQLite in sight.
//
// Required keys (the model needs them; absence is a failure): pose/data, pose/normalize,
// audio/log_mel_400. Every other key is optional: when absent the interval is catalogued with that
// modality marked absent and a note "missing key text/bert".
//
// Checks, in order: required keys present; shapes (columns) as in docs/pats-format.md; pose/normalize,
// pose/confidence, text/bert, text/tokens and text/w2v have exactly T rows (T = pose/data rows);
// audio lengths agree with T / 15 s by time: log_mel_400 at 100 frames/s within
// kAudioToleranceSeconds, log_mel_512 at any rate native_sr / 512 for native_sr in 8..48 kHz;
// the CSV duration (when given) agrees with T / 15 s within kCsvToleranceSeconds; all float values
// finite; T >= kSegmentFrames (at least one full segment).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "storage/pats_h5.h"
#include "storage/pats_interval.h"

namespace zsm {

enum class PatsRows {
  kAny,          // no row-count check (audio/silence: "about 2T" in real PATS)
  kPoseFrames,   // exactly T rows
  kMel400Rate,   // 100 rows per second of T / 15 s
  kMel512Rates,  // native_sr / 512 rows per second, native_sr in [8 kHz, 48 kHz]
};

struct PatsKeyRule {
  const char* key;
  bool required;
  std::size_t columns;  // 0: a 1-D key
  PatsRows rows;
};

inline constexpr PatsKeyRule kPatsKeyRules[] = {
    {pats_key::kPoseData, true, kPatsPoseColumns, PatsRows::kPoseFrames},
    {pats_key::kPoseNormalize, true, kPatsPoseColumns, PatsRows::kPoseFrames},
    {pats_key::kPoseConfidence, false, kPatsPoseColumns, PatsRows::kPoseFrames},
    {pats_key::kLogMel400, true, kLogMel400Bins, PatsRows::kMel400Rate},
    {pats_key::kLogMel512, false, kLogMel512Bins, PatsRows::kMel512Rates},
    {pats_key::kSilence, false, 0, PatsRows::kAny},
    {pats_key::kTextBert, false, kBertDim, PatsRows::kPoseFrames},
    {pats_key::kTextTokens, false, 0, PatsRows::kPoseFrames},
    {pats_key::kTextW2v, false, 300, PatsRows::kPoseFrames},
};

inline constexpr double kMel400FramesPerSecond = 100.0;
inline constexpr double kMinNativeSampleRate = 8000.0;
inline constexpr double kMaxNativeSampleRate = 48000.0;
inline constexpr double kAudioToleranceSeconds = 0.1;  // 10 log_mel_400 frames, 1.5 pose frames
inline constexpr double kCsvToleranceSeconds = 0.25;

struct PatsValidation {
  std::vector<std::string> problems;  // empty when the interval is usable
  std::vector<std::string> notes;     // "missing key text/bert": absent optional keys
  std::size_t frames = 0;
  bool has_pose = false, has_log_mel_400 = false, has_log_mel_512 = false, has_bert = false,
       has_tokens = false;

  bool ok() const { return problems.empty(); }
  // All problems, "; "-joined: the reason recorded for a failed interval.
  std::string reason() const;
};

// `interval` as read with read_pats_interval (absent keys are empty optionals). `csv_seconds` is
// end_time - start_time of the interval's CSV row, when there is one.
PatsValidation validate_pats_interval(const PatsInterval& interval, std::optional<double> csv_seconds = std::nullopt);

// The same checks and messages from what probe_pats_image found (shapes and non-finite counts):
// ingest validates a file without copying its data. Keys in `facts.unreadable` count as absent
// here; the caller decides what an unreadable key means.
PatsValidation validate_pats_facts(const PatsImageFacts& facts, std::optional<double> csv_seconds = std::nullopt);

// Number of NaN or infinite values in data[0, count); `first` gets the index of the first one.
std::size_t count_non_finite(const float* data, std::size_t count, std::size_t* first = nullptr);
std::size_t count_non_finite(const double* data, std::size_t count, std::size_t* first = nullptr);

}  // namespace zsm
