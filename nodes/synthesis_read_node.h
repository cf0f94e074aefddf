#pragma once
// Flow-graph node "synthesis_read": a batch of SynthesisJob -> SynthesisInputBatch. For each job:
// reads the source interval file (every key: the output copies its audio and text), cuts the
// model's content inputs from it (model/interval_features.h; text and mel rows, as many frames as
// text/bert covers, noted when fewer than the pose), and resolves the style with the given
// function. A job that fails is passed on with its stage and reason. Never throws. Safe to run
// concurrently when `style` is.
#include <functional>
#include <string>
#include <vector>

#include "model/model_config.h"
#include "nodes/synthesis_job.h"

namespace zsm {

// The style vector of a job (already mixed and scaled); throws zsm::Error with the reason.
using SynthesisStyleFn = std::function<std::vector<float>(const SynthesisJob&)>;

class SynthesisReadNode {
 public:
  static constexpr const char* kName = "synthesis_read";
  SynthesisReadNode(ModelConfig config, SynthesisStyleFn style) : config_(std::move(config)), style_(std::move(style)) {}
  SynthesisInputBatch operator()(const std::vector<SynthesisJob>& jobs) const;
  SynthesisInput read_one(const SynthesisJob& job) const;

 private:
  ModelConfig config_;
  SynthesisStyleFn style_;
};

}  // namespace zsm
