#pragma once
// Training segments over cached, normalised intervals: the content of a sample is one segment, its
// style input another segment of the same speaker (not overlapping it when the speaker has one).
// Torch-free: it fills plain float buffers that the trainer wraps as tensors.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "model/interval_features.h"

namespace zsm {

class SegmentDataset {
 public:
  struct Segment {
    std::size_t interval = 0;
    std::size_t first = 0;
  };

  SegmentDataset() = default;
  // `intervals` already normalised; segments cut at 0, hop, 2 hop, ... while `frames` fit.
  SegmentDataset(std::vector<IntervalFeatures> intervals, std::size_t frames, std::size_t hop);

  std::size_t size() const { return segments_.size(); }
  std::size_t segment_frames() const { return frames_; }
  const Segment& segment(std::size_t i) const { return segments_[i]; }
  const IntervalFeatures& interval_of(std::size_t i) const { return intervals_[segments_[i].interval]; }
  const std::vector<IntervalFeatures>& intervals() const { return intervals_; }
  std::vector<std::string> speakers() const;
  const std::vector<std::size_t>& segments_of(const std::string& speaker) const;

  // Another segment of the same speaker, chosen by `draw` (any 64-bit number): one that does not
  // overlap segment i when there is one, else any other, else i itself.
  std::size_t style_partner(std::size_t i, std::uint64_t draw) const;

  // Copies the frames of the given segments into row-major (n, frames, width) buffers.
  void fill(const std::vector<std::size_t>& indices, std::vector<float>& text, std::vector<float>& mel,
            std::vector<float>& pose) const;

 private:
  std::vector<IntervalFeatures> intervals_;
  std::vector<Segment> segments_;
  std::map<std::string, std::vector<std::size_t>> by_speaker_;
  std::size_t frames_ = 0;
};

}  // namespace zsm
