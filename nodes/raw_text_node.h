#pragma once
// Flow-graph node "raw_text": RawVideoJob -> RawText. Reads the video's word timings and, when
// given, its word pieces (<stem>.bert.npy, .tokens.npy, .word_pieces.csv; see nodes/raw_video_job.h)
// and checks they fit together. The alignment to pose frames happens once the frame count is known
// (nodes/raw_interval_assembly_node).
// Absent text is not a failure (`status` is kAbsent and says what is missing). Never throws: a
// corrupt file, an incomplete set of word-piece files, word pieces without word timings, or counts
// that do not fit make `status` a failure, naming the file.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/outcome_status.h"
#include "nodes/raw_video_job.h"
#include "storage/word_timings.h"
#include "text/word_piece_alignment.h"

namespace zsm {

struct RawText {
  std::size_t index = 0;
  std::vector<WordTiming> words;
  std::optional<WordPieces> pieces;  // set when the three word-piece files are given and fit
  OutcomeStatus status;              // kOk, kAbsent (why text/bert and text/tokens are), or a failure
};

class RawTextNode {
 public:
  static constexpr const char* kName = "raw_text";
  RawText operator()(const RawVideoJob& job) const;
};

}  // namespace zsm
