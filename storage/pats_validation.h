#pragma once
// What ingest requires of a PATS interval, as one table (kPatsKeyRules), and the check itself: a
// plain function on an interval already in memory, no HDF5 or SQLite in sight.
//
// Required keys (the model needs them; absence is a failure): pose/data, pose/normalize,
// audio/log_mel_400. Every other key is optional: when absent the interval is catalogued with that
// modality marked absent and a note "missing key text/bert".
//
// Checks, in order: required keys present; shapes (columns) as in docs/pats-format.md; all float
// values finite; the required keys together cover at least one kSegmentFrames window. A CSV
// duration (when given) that differs from T / 15 s by more than kCsvToleranceSeconds is a note.
//
// Lengths follow PATS' own loader (chahuja/pats data/dataUtils.py, MiniData), which never requires
// equal lengths: each modality is read at its own rate, the same windows are cut from the start of
// each, and as many windows are used as the modalities allow. So a length that disagrees with the
// pose (T = pose/data rows) is a note, never a failure by itself: pose/normalize, pose/confidence
// and the text keys at 15 rows per second, audio/log_mel_400 at 100 per second (by time, within
// kAudioToleranceSeconds), log_mel_512 at any native_sr / 512 for native_sr in 8..192 kHz,
// audio/silence at 2 values per pose frame. `covered_frames` is how many pose frames the required
// keys (pose/data, pose/normalize, log_mel_400) all cover: segments are cut there. `text_frames` is
// how many frames text/bert covers (0 without it): consumers that need text use the segments that
// lie inside it.
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "storage/pats_h5.h"
#include "core/pats_interval.h"

namespace zsm {

enum class PatsRows {
  kAny,          // no row-count check
  kPoseFrames,   // T rows (15 per second)
  kTwoPerFrame,  // 2T values (audio/silence)
  kMel400Rate,   // 100 rows per second of T / 15 s
  kMel512Rates,  // native_sr / 512 rows per second, native_sr in [8 kHz, 192 kHz]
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
    {pats_key::kSilence, false, 0, PatsRows::kTwoPerFrame},
    {pats_key::kTextBert, false, kBertDim, PatsRows::kPoseFrames},
    {pats_key::kTextTokens, false, 0, PatsRows::kPoseFrames},
    {pats_key::kTextW2v, false, 300, PatsRows::kPoseFrames},
};

inline constexpr double kMel400FramesPerSecond = 100.0;
inline constexpr double kMinNativeSampleRate = 8000.0;
inline constexpr double kMaxNativeSampleRate = 192000.0;  // studio audio is recorded at 96 and 192 kHz
inline constexpr double kAudioToleranceSeconds = 0.1;  // 10 log_mel_400 frames, 1.5 pose frames
inline constexpr double kCsvToleranceSeconds = 0.25;

struct PatsValidation {
  std::vector<std::string> problems;  // empty when the interval is usable
  std::vector<std::string> notes;     // "missing key text/bert", lengths that differ from the pose
  std::size_t frames = 0;          // T: pose/data rows
  std::size_t covered_frames = 0;  // frames every required key covers (segments are cut here)
  std::size_t text_frames = 0;     // frames text/bert covers, at most T (0 without text/bert)
  // Frames below covered_frames whose pose/data row is all zeros (no pose: a person not detected),
  // ascending: no segment covers them (segment_starts), said in a note.
  std::vector<std::size_t> frames_without_pose;
  std::size_t length_notes = 0;    // notes about a length that disagrees with the pose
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
// here: a required one as "missing key" (callers that fail on the unreadable key's own problem
// check facts.unreadable first), an optional one as the note "KEY unreadable, left out: PROBLEM",
// after the other notes.
PatsValidation validate_pats_facts(const PatsImageFacts& facts, std::optional<double> csv_seconds = std::nullopt);

// The optional keys but text/bert: the keys the model never reads (it reads pose/normalize,
// audio/log_mel_400 and text/bert; synthesis places its output with pose/data). A reader of the
// model's inputs leaves these out when they do not read (read_pats_interval_leaving_out), as ingest
// catalogs the interval without them.
const std::set<std::string>& pats_keys_the_model_ignores();

// Resets each key of pats_keys_the_model_ignores() whose values the model could not use (NaN,
// infinite, beyond float32: what validate_pats_facts leaves out) and returns (key, problem) for
// each: a reader that copies the keys on (synthesize) leaves out what ingest left out.
std::vector<std::pair<std::string, std::string>> leave_out_unusable_keys(PatsInterval& interval);

// "KEY unreadable, left out: PROBLEM": how ingest and the model's readers say they left a key out.
std::string left_out_note(const std::string& key, const std::string& problem);

// "KEY has N NaN or infinite value(s) (first at row R, column C)": one wording for ingest's
// validation and for the model's readers, which check again what they read (a file can change
// after ingest). `first` is the flat index, `columns` the key's width.
std::string non_finite_problem(const std::string& key, std::size_t count, std::uint64_t first, std::uint64_t columns);

// Number of NaN or infinite values in data[0, count); `first` gets the index of the first one.
std::size_t count_non_finite(const float* data, std::size_t count, std::size_t* first = nullptr);
std::size_t count_non_finite(const double* data, std::size_t count, std::size_t* first = nullptr);

}  // namespace zsm
