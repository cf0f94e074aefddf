#include "nodes/segment_features_node.h"

#include "core/error.h"

namespace zsm {

StyleBuildSegments SegmentFeaturesNode::operator()(const StyleBuildJob& job) const {
  StyleBuildSegments out;
  out.index = job.index;
  const auto frames = static_cast<std::size_t>(config_.segment_frames);
  for (const auto& iv : job.intervals) {
    IntervalFeatures features;
    try {
      features = load_interval_features(iv.file, config_);
    } catch (const Error& e) {
      out.failures.push_back({iv.speaker, iv.first_frames.size(), e.what()});
      continue;
    }
    std::size_t too_short = 0;
    for (const std::size_t first : iv.first_frames) {
      if (first + frames > features.frames()) {
        ++too_short;
        continue;
      }
      StyleBuildSegment s;
      s.speaker = iv.speaker;
      s.split = iv.split;
      s.interval_id = iv.interval_id;
      s.first_frame = first;
      s.features = slice_frames(features, first, frames);
      s.features.interval_id = iv.interval_id;
      s.features.speaker = iv.speaker;
      s.features.split = iv.split;
      out.segments.push_back(std::move(s));
    }
    if (too_short)
      out.failures.push_back({iv.speaker, too_short,
                              iv.file + ": has " + std::to_string(features.frames()) +
                                  " frames, fewer than the catalog's segments need (re-run ingest)"});
  }
  return out;
}

}  // namespace zsm
