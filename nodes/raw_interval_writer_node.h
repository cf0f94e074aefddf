#pragma once
// Flow-graph node "raw_interval_writer": RawAssembledInterval -> RawVideoOutcome. Writes
// <pats_out>/processed/<speaker>/<interval_id>.h5 (storage/pats_h5: temporary file, then rename);
// an existing file with the same bytes is kept as it is (mtime too), so a rerun finds it unchanged.
// A failed video leaves no file: a stale one from an earlier run is removed, so the PATS listing
// never finds a file without a CSV row. Runs serially (HDF5). Never throws.
#include <string>

#include "nodes/raw_interval_assembly_node.h"
#include "nodes/raw_video_outcome.h"

namespace zsm {

// <pats_out>/processed/<speaker>/<interval_id>.h5
std::string raw_interval_h5_path(const std::string& pats_out, const std::string& speaker,
                                 const std::string& interval_id);

class RawIntervalWriterNode {
 public:
  static constexpr const char* kName = "raw_interval_writer";
  explicit RawIntervalWriterNode(std::string pats_out) : pats_out_(std::move(pats_out)) {}
  RawVideoOutcome operator()(RawAssembledInterval assembled) const;

 private:
  std::string pats_out_;
};

}  // namespace zsm
