#pragma once
// Messages of the style build graph (pipeline/style_build_graph.h): catalog intervals to read, the
// segments cut from them, and their style vectors. Every message names the segments it stands for,
// read or failed, so the writer knows when a speaker is complete whatever order messages arrive in.
#include <cstddef>
#include <string>
#include <vector>

#include "model/interval_features.h"

namespace zsm {

// One catalog interval and the first frames of its segments to embed.
struct StyleBuildInterval {
  std::string speaker, split, interval_id;
  std::string file;  // resolved with Catalog::resolve_path
  std::vector<std::size_t> first_frames;
};

// A few whole intervals, about one style batch of segments.
struct StyleBuildJob {
  std::size_t index = 0;
  std::vector<StyleBuildInterval> intervals;
};

// Segments that could not be used: how many, of which speaker, and why.
struct StyleBuildFailure {
  std::string speaker;
  std::size_t segments = 0;
  std::string reason;
};

struct StyleBuildSegment {
  std::string speaker, split, interval_id;
  std::size_t first_frame = 0;
  IntervalFeatures features;  // config.segment_frames raw frames
};

struct StyleBuildSegments {
  std::size_t index = 0;
  std::vector<StyleBuildSegment> segments;
  std::vector<StyleBuildFailure> failures;
};

struct StyleBuildVector {
  std::string speaker, split, interval_id;
  std::size_t first_frame = 0;
  std::vector<float> values;
};

struct StyleBuildVectors {
  std::size_t index = 0;
  std::vector<StyleBuildVector> vectors;
  std::vector<StyleBuildFailure> failures;
};

}  // namespace zsm
