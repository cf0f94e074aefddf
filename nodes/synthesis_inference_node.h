#pragma once
// Flow-graph node "synthesis_inference": SynthesisInputBatch -> SynthesisResultBatch. The windows
// of all the batch's readable pairs go through the model together (model/interval_synthesis.h
// synthesize_intervals: generate_batch calls of at most `max_windows` windows). Failed inputs pass
// through; when the batch fails as a whole, each pair is retried alone so that only the one at
// fault is marked (stage "model"). Serial (one model). Never throws.
#include <cstddef>

#include "nodes/synthesis_job.h"

namespace zsm {

class ZsmstmRunner;

class SynthesisInferenceNode {
 public:
  static constexpr const char* kName = "synthesis_inference";
  SynthesisInferenceNode(const ZsmstmRunner& runner, std::size_t max_windows) : runner_(runner), max_windows_(max_windows) {}
  SynthesisResultBatch operator()(SynthesisInputBatch batch) const;

 private:
  const ZsmstmRunner& runner_;
  std::size_t max_windows_;
};

}  // namespace zsm
