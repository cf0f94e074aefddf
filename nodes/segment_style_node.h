#pragma once
// Flow-graph node "segment_style": StyleBuildSegments -> StyleBuildVectors. The style encoder's
// h_style of each segment, through ZsmstmRunner::segment_styles in batches of at most `batch`
// segments. Runs serially (libtorch uses its own threads inside).
#include <cstddef>

#include "model/zsmstm_runner.h"
#include "nodes/style_build_messages.h"

namespace zsm {

class SegmentStyleNode {
 public:
  static constexpr const char* kName = "segment_style";
  // `runner` must outlive the node.
  SegmentStyleNode(const ZsmstmRunner& runner, std::size_t batch) : runner_(runner), batch_(batch ? batch : 1) {}
  StyleBuildVectors operator()(StyleBuildSegments segments) const;

 private:
  const ZsmstmRunner& runner_;
  std::size_t batch_;
};

}  // namespace zsm
