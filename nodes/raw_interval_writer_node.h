#pragma once
// Flow-graph node "raw_interval_writer": RawAssembledInterval -> RawVideoOutcome. Writes
// <pats_out>/processed/<speaker>/<interval_id>.h5 (storage/pats_h5: temporary file, then rename);
// an existing file with the same bytes is kept as it is (mtime too), so a rerun finds it unchanged;
// and the interval's speech as raw/<speaker>_cropped/<interval_id>.m4a (below).
// A failed video leaves no file: a stale one from an earlier run is removed, so the PATS listing
// never finds a file without a CSV row. Runs serially (HDF5). Never throws.
#include <string>

#include "nodes/raw_interval_assembly_node.h"
#include "nodes/raw_video_outcome.h"

namespace zsm {

// <pats_out>/processed/<speaker>/<interval_id>.h5
std::string raw_interval_h5_path(const std::string& pats_out, const std::string& speaker,
                                 const std::string& interval_id);
// <pats_out>/raw/<speaker>_cropped/<interval_id>.m4a: the interval's speech, where PATS keeps its
// intervals' audio (AAC at kRawSpeechRate, mono, sample 0 at pose frame 0), which `study` plays
// and `render --audio` takes. Reproducible bytes, as the .h5.
std::string raw_interval_audio_path(const std::string& pats_out, const std::string& speaker,
                                    const std::string& interval_id);

class RawIntervalWriterNode {
 public:
  static constexpr const char* kName = "raw_interval_writer";
  // The interval's audio file is written when the assembly carries its speech (RawAudioNode keeps
  // it); without, a stale one goes.
  explicit RawIntervalWriterNode(std::string pats_out) : pats_out_(std::move(pats_out)) {}
  RawVideoOutcome operator()(RawAssembledInterval assembled) const;

 private:
  std::string pats_out_;
};

}  // namespace zsm
