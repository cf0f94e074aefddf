#include "nodes/segment_style_node.h"

#include <algorithm>

namespace zsm {

StyleBuildVectors SegmentStyleNode::operator()(StyleBuildSegments in) const {
  StyleBuildVectors out;
  out.index = in.index;
  out.failures = std::move(in.failures);
  for (std::size_t begin = 0; begin < in.segments.size(); begin += batch_) {
    const std::size_t end = std::min(in.segments.size(), begin + batch_);
    std::vector<IntervalFeatures> batch;
    batch.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i) batch.push_back(std::move(in.segments[i].features));
    auto styles = runner_.segment_styles(batch);
    for (std::size_t i = begin; i < end; ++i) {
      auto& s = in.segments[i];
      out.vectors.push_back({std::move(s.speaker), std::move(s.split), std::move(s.interval_id), s.first_frame,
                             std::move(styles[i - begin])});
    }
  }
  return out;
}

}  // namespace zsm
