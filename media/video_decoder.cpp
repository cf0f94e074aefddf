#include "media/video_decoder.h"

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "media/libav_raii.h"
#include "media/stream_decoder.h"

namespace zsm {

namespace {

void copy_plane(const uint8_t* src, int src_stride, cv::Mat& dst) {
  for (int r = 0; r < dst.rows; ++r) std::memcpy(dst.ptr(r), src + static_cast<std::ptrdiff_t>(r) * src_stride, static_cast<std::size_t>(dst.cols));
}

}  // namespace

bool has_spare_row(const cv::Mat& m) {
  return m.u != nullptr && m.data == m.u->data && m.u->size >= (static_cast<std::size_t>(m.rows) + 1) * m.step[0];
}

struct VideoDecoder::Impl {
  Impl(const std::string& p, const VideoDecoderOptions& o)
      : options(o), decoder(p, AVMEDIA_TYPE_VIDEO, {.threads = o.threads}), frame(media::make_frame()) {}

  VideoDecoderOptions options;
  media::StreamDecoder decoder;
  media::FramePtr frame;
  media::SwsContextPtr sws;
  int sws_width = 0;
  int sws_height = 0;
  int sws_format = -1;
  double last_pts = 0;
  long frames = 0;

  void to_yuv420(const AVFrame* f, Yuv420Image& out);
};

// yuv420p frames are copied plane by plane (cropped to even sizes); anything else (other chroma
// layouts, full-range yuvj420p, RGB, 10-bit) goes through libswscale to limited-range yuv420p,
// from the same even-sized top-left part of the frame: cropped too, never rescaled.
void VideoDecoder::Impl::to_yuv420(const AVFrame* f, Yuv420Image& out) {
  Impl& d = *this;
  const int w = f->width & ~1, h = f->height & ~1;
  if (w <= 0 || h <= 0) throw InputError(d.decoder.path(), "has a video frame smaller than 2x2 pixels");
  out = make_yuv420_image(w, h);
  if (f->format == AV_PIX_FMT_YUV420P) {
    copy_plane(f->data[0], f->linesize[0], out.y);
    copy_plane(f->data[1], f->linesize[1], out.u);
    copy_plane(f->data[2], f->linesize[2], out.v);
    return;
  }
  if (!d.sws || f->width != d.sws_width || f->height != d.sws_height || f->format != d.sws_format) {
    d.sws.reset(sws_getContext(w, h, static_cast<AVPixelFormat>(f->format), w, h, AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr,
                               nullptr));
    if (!d.sws) {
      const char* name = av_get_pix_fmt_name(static_cast<AVPixelFormat>(f->format));
      throw InputError(d.decoder.path(), std::string("has video in pixel format ") + (name ? name : "?") +
                                             " that libswscale cannot convert");
    }
    d.sws_width = f->width;
    d.sws_height = f->height;
    d.sws_format = f->format;
  }
  uint8_t* dst[4] = {out.y.data, out.u.data, out.v.data, nullptr};
  int dst_stride[4] = {static_cast<int>(out.y.step[0]), static_cast<int>(out.u.step[0]), static_cast<int>(out.v.step[0]), 0};
  sws_scale(d.sws.get(), f->data, f->linesize, 0, h, dst, dst_stride);
}

VideoDecoder::VideoDecoder(const std::string& path) : VideoDecoder(path, VideoDecoderOptions{}) {}

VideoDecoder::VideoDecoder(const std::string& path, const VideoDecoderOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}

VideoDecoder::~VideoDecoder() = default;
VideoDecoder::VideoDecoder(VideoDecoder&&) noexcept = default;
VideoDecoder& VideoDecoder::operator=(VideoDecoder&&) noexcept = default;

bool VideoDecoder::next(VideoFrame& out) {
  Impl& d = *impl_;
  if (!d.decoder.next(d.frame.get())) return false;
  AVFrame* f = d.frame.get();
  double t = d.decoder.frame_seconds(f);
  if (std::isnan(t)) {  // no timestamp: one nominal frame after the previous frame
    const double fps = nominal_fps();
    t = d.frames == 0 ? 0.0 : d.last_pts + (fps > 0 ? 1.0 / fps : 0.0);
  }
  d.last_pts = t;
  ++d.frames;
  out.pts_seconds = t;
  if (d.options.yuv420) {
    out.bgr.release();
    d.to_yuv420(f, out.yuv);
    return true;
  }
  if (!d.options.convert_to_bgr) {
    out.bgr.release();
    return true;
  }
  // The size or pixel format may change mid-stream: (re)build the converter when it does.
  if (!d.sws || f->width != d.sws_width || f->height != d.sws_height || f->format != d.sws_format) {
    d.sws.reset(sws_getContext(f->width, f->height, static_cast<AVPixelFormat>(f->format), f->width, f->height,
                               AV_PIX_FMT_BGR24, SWS_BICUBIC, nullptr, nullptr, nullptr));
    if (!d.sws)
      throw InputError(d.decoder.path(), std::string("has video in pixel format ") +
                                             (av_get_pix_fmt_name(static_cast<AVPixelFormat>(f->format))
                                                  ? av_get_pix_fmt_name(static_cast<AVPixelFormat>(f->format))
                                                  : "?") +
                                             " that libswscale cannot convert");
    // Honour the stream's YUV matrix (BT.709 for most HD video) and range, as the ffmpeg CLI's
    // scale filter does; when the stream leaves them unspecified, BT.601 limited range (FFmpeg's
    // and OpenCV's default).
    if (d.sws) {
      const int matrix = f->colorspace == AVCOL_SPC_UNSPECIFIED ? SWS_CS_DEFAULT : static_cast<int>(f->colorspace);
      const int src_full = f->color_range == AVCOL_RANGE_JPEG ? 1 : 0;
      sws_setColorspaceDetails(d.sws.get(), sws_getCoefficients(matrix), src_full, sws_getCoefficients(SWS_CS_DEFAULT), 0,
                               0, 1 << 16, 1 << 16);
    }
    d.sws_width = f->width;
    d.sws_height = f->height;
    d.sws_format = f->format;
  }
  // libswscale's SIMD output stores whole vectors and may write past the last pixel of a row (and
  // so past the end of the image); the buffer gets one spare row, and the frame is its first rows.
  if (out.bgr.rows != f->height || out.bgr.cols != f->width || out.bgr.type() != CV_8UC3 || !has_spare_row(out.bgr)) {
    cv::Mat padded(f->height + 1, f->width, CV_8UC3);
    out.bgr = padded.rowRange(0, f->height);
  }
  uint8_t* dst[4] = {out.bgr.data, nullptr, nullptr, nullptr};
  int dst_stride[4] = {static_cast<int>(out.bgr.step[0]), 0, 0, 0};
  sws_scale(d.sws.get(), f->data, f->linesize, 0, f->height, dst, dst_stride);
  return true;
}

double VideoDecoder::nominal_fps() const { return media::nominal_frame_rate(impl_->decoder.stream()); }

int VideoDecoder::width() const { return impl_->decoder.codec()->width; }
int VideoDecoder::height() const { return impl_->decoder.codec()->height; }

int VideoDecoder::rotation_degrees() const { return media::display_rotation_degrees(impl_->decoder.stream()); }
std::optional<FrameOrientation> VideoDecoder::orientation() const { return media::display_orientation(impl_->decoder.stream()); }

double VideoDecoder::duration_seconds() const {
  return media::stream_duration_seconds(impl_->decoder.format(), impl_->decoder.stream());
}

std::optional<double> VideoDecoder::declared_end_seconds() const { return impl_->decoder.declared_end_seconds(); }

VideoColourTags VideoDecoder::colour_tags() const {
  const AVCodecParameters* p = impl_->decoder.stream()->codecpar;
  return {static_cast<int>(p->color_space), static_cast<int>(p->color_primaries), static_cast<int>(p->color_trc)};
}

const std::string& VideoDecoder::path() const { return impl_->decoder.path(); }

}  // namespace zsm
