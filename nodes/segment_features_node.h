#pragma once
// Flow-graph node "segment_features": StyleBuildJob -> StyleBuildSegments. Reads each interval's
// model inputs once (load_interval_features) and slices its segments (slice_frames); an interval
// that cannot be read fails its segments with the reason, and the batch goes on.
#include "model/model_config.h"
#include "nodes/style_build_messages.h"

namespace zsm {

class SegmentFeaturesNode {
 public:
  static constexpr const char* kName = "segment_features";
  explicit SegmentFeaturesNode(ModelConfig config) : config_(std::move(config)) {}
  StyleBuildSegments operator()(const StyleBuildJob& job) const;

 private:
  ModelConfig config_;
};

}  // namespace zsm
