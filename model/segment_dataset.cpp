#include "model/segment_dataset.h"

#include <algorithm>

#include "core/error.h"

namespace zsm {

SegmentDataset::SegmentDataset(std::vector<IntervalFeatures> intervals, std::size_t frames, std::size_t hop)
    : intervals_(std::move(intervals)), frames_(frames) {
  if (hop == 0) throw Error("segment hop must be > 0");
  for (std::size_t k = 0; k < intervals_.size(); ++k) {
    const auto& f = intervals_[k];
    for (std::size_t first = 0; first + frames <= f.frames(); first += hop) {
      by_speaker_[f.speaker].push_back(segments_.size());
      segments_.push_back(Segment{k, first});
    }
  }
}

std::vector<std::string> SegmentDataset::speakers() const {
  std::vector<std::string> out;
  for (const auto& [speaker, segs] : by_speaker_) out.push_back(speaker);
  return out;
}

const std::vector<std::size_t>& SegmentDataset::segments_of(const std::string& speaker) const {
  static const std::vector<std::size_t> none;
  auto it = by_speaker_.find(speaker);
  return it == by_speaker_.end() ? none : it->second;
}

std::size_t SegmentDataset::style_partner(std::size_t i, std::uint64_t draw) const {
  const Segment& s = segments_[i];
  const auto& same = by_speaker_.at(intervals_[s.interval].speaker);
  std::vector<std::size_t> apart, other;
  for (std::size_t j : same) {
    if (j == i) continue;
    other.push_back(j);
    const Segment& c = segments_[j];
    const std::size_t gap = c.first > s.first ? c.first - s.first : s.first - c.first;
    if (c.interval != s.interval || gap >= frames_) apart.push_back(j);
  }
  const auto& pool = !apart.empty() ? apart : other;
  if (pool.empty()) return i;
  return pool[draw % pool.size()];
}

void SegmentDataset::fill(const std::vector<std::size_t>& indices, std::vector<float>& text,
                          std::vector<float>& mel, std::vector<float>& pose) const {
  if (intervals_.empty()) return;
  const std::size_t tw = intervals_.front().text.cols, mw = intervals_.front().mel.cols,
                    pw = intervals_.front().pose.cols;
  text.resize(indices.size() * frames_ * tw);
  mel.resize(indices.size() * frames_ * mw);
  pose.resize(indices.size() * frames_ * pw);
  for (std::size_t n = 0; n < indices.size(); ++n) {
    const Segment& s = segments_[indices[n]];
    const auto& f = intervals_[s.interval];
    std::copy(f.text.row(s.first), f.text.row(s.first) + frames_ * tw, text.begin() + static_cast<std::ptrdiff_t>(n * frames_ * tw));
    std::copy(f.mel.row(s.first), f.mel.row(s.first) + frames_ * mw, mel.begin() + static_cast<std::ptrdiff_t>(n * frames_ * mw));
    std::copy(f.pose.row(s.first), f.pose.row(s.first) + frames_ * pw, pose.begin() + static_cast<std::ptrdiff_t>(n * frames_ * pw));
  }
}

}  // namespace zsm
