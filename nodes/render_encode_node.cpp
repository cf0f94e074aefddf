#include "nodes/render_encode_node.h"

#include <algorithm>
#include <cmath>

namespace zsm {

RenderEncodeNode::RenderEncodeNode(const std::string& out, const Mp4Settings& settings,
                                   std::unique_ptr<AudioReader> audio, RenderAudioClock clock, double pose_time_origin)
    : writer_(out, settings),
      audio_(std::move(audio)),
      clock_(clock),
      pose_time_origin_(pose_time_origin),
      rate_(settings.audio_sample_rate) {}

RenderEncodeNode::~RenderEncodeNode() = default;

void RenderEncodeNode::operator()(const RenderFrame& frame) {
  if (audio_ && !aligned_) {
    // The audio time at output time 0, on the audio file's clock.
    const double at = clock_ == RenderAudioClock::kSourceContainer ? frame.source_pts : pose_time_origin_ + frame.pose_time;
    const auto offset = static_cast<std::int64_t>(std::llround((at - audio_->start_seconds()) * rate_));
    if (offset >= 0) {
      skip_ = offset;
    } else {  // the audio starts after the first frame: silence until it does
      const std::vector<float> zeros(static_cast<std::size_t>(-offset), 0.0f);
      writer_.add_audio(zeros.data(), zeros.size());
      fed_ += -offset;
      silence_ += -offset;
    }
    aligned_ = true;
  }
  // Audio first, up to the frame's end, so the writer interleaves it with this frame.
  if (audio_) feed_audio_until(frame.pts + frame.duration);
  writer_.add_frame(frame.image, frame.pts, frame.duration);
  ++stats_.frames;
}

void RenderEncodeNode::feed_audio_until(double output_seconds) {
  const auto target = static_cast<std::int64_t>(std::llround(output_seconds * rate_));
  while (fed_ < target) {
    if (buffer_pos_ >= buffer_.size()) {
      buffer_.clear();
      buffer_pos_ = 0;
      if (audio_done_ || !audio_->read(buffer_)) {
        audio_done_ = true;
        const std::vector<float> zeros(static_cast<std::size_t>(target - fed_), 0.0f);
        writer_.add_audio(zeros.data(), zeros.size());
        silence_ += target - fed_;
        fed_ = target;
        return;
      }
    }
    if (skip_ > 0) {
      const auto drop = std::min<std::int64_t>(skip_, static_cast<std::int64_t>(buffer_.size() - buffer_pos_));
      buffer_pos_ += static_cast<std::size_t>(drop);
      skip_ -= drop;
      continue;
    }
    const auto take = std::min<std::int64_t>(target - fed_, static_cast<std::int64_t>(buffer_.size() - buffer_pos_));
    writer_.add_audio(buffer_.data() + buffer_pos_, static_cast<std::size_t>(take));
    buffer_pos_ += static_cast<std::size_t>(take);
    fed_ += take;
  }
}

RenderEncodeStats RenderEncodeNode::finish() {
  if (audio_) feed_audio_until(writer_.video_seconds());
  std::int64_t left = 0;  // what the audio still holds past the video's end
  if (audio_ && !audio_done_ && rate_ > 0) {
    const auto most = static_cast<std::int64_t>(RenderEncodeStats::kMaxCutCounted * rate_);
    left = static_cast<std::int64_t>(buffer_.size() - buffer_pos_) - skip_;
    while (left < most) {
      buffer_.clear();
      buffer_pos_ = 0;
      if (!audio_->read(buffer_)) break;
      left += static_cast<std::int64_t>(buffer_.size());
    }
    left = std::clamp<std::int64_t>(left, 0, most);
  }
  writer_.finish();
  stats_.video_seconds = writer_.video_seconds();
  if (rate_ > 0) {
    stats_.audio_seconds = static_cast<double>(fed_) / rate_;
    stats_.audio_silence_seconds = static_cast<double>(silence_) / rate_;
    stats_.audio_cut_seconds = static_cast<double>(left) / rate_;
  }
  return stats_;
}

}  // namespace zsm
