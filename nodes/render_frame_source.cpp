#include "nodes/render_frame_source.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "media/yuv420_image.h"

namespace zsm {

std::ptrdiff_t pose_frame_at(double pose_time) {
  return static_cast<std::ptrdiff_t>(std::floor(pose_time * 15.0 + 1e-6));
}

RenderFrameSource::RenderFrameSource(const RenderSourceOptions& options) : options_(options) {
  if (!options_.video.empty()) {
    VideoDecoderOptions vo;
    vo.threads = options_.decoder_threads;
    vo.yuv420 = true;
    decoder_ = std::make_unique<VideoDecoder>(options_.video, vo);
    orientation_ = decoder_->orientation();
  } else if (options_.canvas.width <= 0 || options_.canvas.height <= 0 || options_.canvas.width % 2 ||
             options_.canvas.height % 2 || !(options_.canvas_fps > 0)) {
    throw Error("canvas size must be positive and even and its frame rate positive");
  }
}

cv::Size RenderFrameSource::frame_size() const {
  if (!decoder_) return options_.canvas;
  const cv::Size stored{decoder_->width() & ~1, decoder_->height() & ~1};
  return orientation_ && orientation_->transpose ? cv::Size(stored.height, stored.width) : stored;
}

cv::Size RenderFrameSource::source_size() const {
  return decoder_ ? cv::Size(decoder_->width(), decoder_->height()) : options_.canvas;
}

int RenderFrameSource::source_rotation() const { return decoder_ ? decoder_->rotation_degrees() : 0; }

std::optional<FrameOrientation> RenderFrameSource::source_orientation() const { return orientation_; }

VideoColourTags RenderFrameSource::colour_tags() const { return decoder_ ? decoder_->colour_tags() : VideoColourTags{}; }

double RenderFrameSource::nominal_fps() const { return decoder_ ? decoder_->nominal_fps() : options_.canvas_fps; }

bool RenderFrameSource::decode(RenderFrame& out) {
  if (!decoder_) {  // canvas: frame i at i / fps on the poses' clock
    const double t = static_cast<double>(next_index_) / options_.canvas_fps;
    if (!(t < options_.pose_end)) return false;
    out.pose_time = t;
    out.source_pts = t;
    out.duration = 1.0 / options_.canvas_fps;
    out.image = make_yuv420_image(options_.canvas.width, options_.canvas.height, options_.background);
    return true;
  }
  VideoFrame f;
  if (!decoder_->next(f)) return false;
  if (!started_) {
    first_video_pts_ = f.pts_seconds;
    started_ = true;
  }
  out.source_pts = f.pts_seconds;
  out.pose_time = (f.pts_seconds - first_video_pts_) - options_.pose_start;
  out.image = orientation_ && !orientation_->identity() ? oriented_yuv420(f.yuv, *orientation_) : std::move(f.yuv);
  return true;
}

std::optional<RenderFrame> RenderFrameSource::next() {
  while (!done_) {
    RenderFrame f;
    if (!decode(f)) {
      done_ = video_ended_ = true;
      break;
    }
    if (pending_) {  // the pending frame lasts until this one
      const double d = f.source_pts - pending_->source_pts;
      if (d > 0) pending_->duration = last_duration_ = d;
    }
    if (f.pose_time < -1e-9) continue;  // before the poses start
    if (!(f.pose_time < options_.pose_end)) {
      done_ = true;  // past the poses' end: the rest of the video is not rendered
      break;
    }
    if (!have_first_rendered_) {
      first_rendered_pose_time_ = f.pose_time;
      have_first_rendered_ = true;
    }
    f.index = next_index_++;
    f.pts = f.pose_time - first_rendered_pose_time_;
    if (!decoder_) f.duration = 1.0 / options_.canvas_fps;
    std::optional<RenderFrame> out = std::move(pending_);
    pending_ = std::move(f);
    if (out) return out;
  }
  if (pending_) {
    std::optional<RenderFrame> out = std::move(pending_);
    pending_.reset();
    if (!(out->duration > 0)) {
      // The last frame (its packet gives no duration, or the next frame had the same time): as long
      // as the frame before it (a variable-rate video's nominal rate is often its fastest, not its
      // last), else one nominal frame; the video's own last frame until the stream's stated end
      // when that comes after it, for at most 4 such frames (a file may lack a stated tail of up to
      // 0.5 s before check_complete calls it truncated: the frame is not frozen over all of it).
      const double fps = nominal_fps();
      const double usual = last_duration_ > 0 ? last_duration_ : (fps > 0 ? 1.0 / fps : 1.0 / 30);
      const std::optional<double> end = video_ended_ && decoder_ ? decoder_->declared_end_seconds() : std::nullopt;
      const double to_end = end ? *end - out->source_pts : 0.0;
      out->duration = to_end > 1e-6 ? std::min(to_end, 4 * usual) : usual;
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace zsm
