#pragma once
// Flow-graph node "synthesis_writer": SynthesisResult -> SynthesisOutcome. Writes the job's
// out_path (nodes/synthesized_interval.h layout; storage/pats_h5 writes a temporary name and
// renames, so a failed or killed write leaves no half file; the folder is created). A failed pair
// writes nothing and removes no earlier file. Serial (HDF5). Never throws.
#include <string>
#include <vector>

#include "nodes/synthesis_job.h"

namespace zsm {

struct SynthesisWriterSettings {
  std::vector<int> joints;  // the model's joint subset
  std::string checkpoint_hash, checkpoint_config, windowing;
};

class SynthesisWriterNode {
 public:
  static constexpr const char* kName = "synthesis_writer";
  explicit SynthesisWriterNode(SynthesisWriterSettings settings) : settings_(std::move(settings)) {}
  SynthesisOutcome operator()(const SynthesisResult& result) const;

 private:
  SynthesisWriterSettings settings_;
};

}  // namespace zsm
