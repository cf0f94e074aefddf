#include "nodes/synthesis_inference_node.h"

#include <exception>

#include "model/interval_synthesis.h"
#include "model/zsmstm_runner.h"

namespace zsm {

SynthesisResultBatch SynthesisInferenceNode::operator()(SynthesisInputBatch batch) const {
  SynthesisResultBatch out(batch.size());
  std::vector<std::size_t> ready;
  std::vector<SynthesisRequest> requests;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    out[i].input = std::move(batch[i]);
    if (out[i].input.failed != SynthesisStage::kNone) continue;
    ready.push_back(i);
    requests.push_back({&out[i].input.content, &out[i].input.style});
  }
  if (requests.empty()) return out;
  try {
    auto poses = synthesize_intervals(runner_, requests, max_windows_);
    for (std::size_t k = 0; k < ready.size(); ++k) out[ready[k]].generated = std::move(poses[k]);
  } catch (const std::exception&) {
    for (std::size_t k = 0; k < ready.size(); ++k) {
      auto& r = out[ready[k]];
      try {
        r.generated = synthesize_intervals(runner_, {requests[k]}, max_windows_).front();
      } catch (const std::exception& e) {
        r.input.failed = SynthesisStage::kModel;
        r.input.reason = r.input.job.source_path + ": synthesis failed: " + e.what();
      }
    }
  }
  return out;
}

}  // namespace zsm
