#include "media/yuv420_image.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace zsm {
namespace {

// Plane headers over an I420 buffer of w x h.
void attach_planes(Yuv420Image& im, int w, int h) {
  uchar* base = im.buffer.data;
  const auto luma = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  im.y = cv::Mat(h, w, CV_8UC1, base);
  im.u = cv::Mat(h / 2, w / 2, CV_8UC1, base + luma);
  im.v = cv::Mat(h / 2, w / 2, CV_8UC1, base + luma + luma / 4);
}

cv::Rect half(const cv::Rect& r) { return {r.x / 2, r.y / 2, r.width / 2, r.height / 2}; }

}  // namespace

Yuv420Image make_yuv420_image(int width, int height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw std::invalid_argument("YUV 4:2:0 image size must be positive and even, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  Yuv420Image im;
  // One spare row after the V plane: libswscale's SIMD output may store past a plane's last pixel.
  cv::Mat padded(height * 3 / 2 + 1, width, CV_8UC1);
  im.buffer = padded.rowRange(0, height * 3 / 2);
  attach_planes(im, width, height);
  return im;
}

Yuv420Image make_yuv420_image(int width, int height, const cv::Scalar& bgr) {
  Yuv420Image im = make_yuv420_image(width, height);
  cv::Mat pixel(2, 2, CV_8UC3, bgr), yuv;
  cv::cvtColor(pixel, yuv, cv::COLOR_BGR2YUV_I420);  // 3 x 2: Y Y / Y Y / U V
  im.y.setTo(yuv.at<uchar>(0, 0));
  im.u.setTo(yuv.at<uchar>(2, 0));
  im.v.setTo(yuv.at<uchar>(2, 1));
  return im;
}

Yuv420Image clone(const Yuv420Image& image) {
  Yuv420Image im;
  im.buffer = image.buffer.clone();
  attach_planes(im, image.width(), image.height());
  return im;
}

cv::Rect even_aligned_rect(const cv::Rect& r, int width, int height) {
  int x0 = std::max(0, r.x), y0 = std::max(0, r.y);
  int x1 = std::min(width, r.x + r.width), y1 = std::min(height, r.y + r.height);
  if (x1 <= x0 || y1 <= y0) return {};
  x0 &= ~1;
  y0 &= ~1;
  x1 = std::min(width, (x1 + 1) & ~1);
  y1 = std::min(height, (y1 + 1) & ~1);
  return {x0, y0, x1 - x0, y1 - y0};
}

cv::Mat yuv420_region_to_bgr(const Yuv420Image& image, const cv::Rect& roi) {
  const int w = roi.width, h = roi.height;
  cv::Mat i420(h * 3 / 2, w, CV_8UC1);
  Yuv420Image tmp;
  tmp.buffer = i420;
  attach_planes(tmp, w, h);
  image.y(roi).copyTo(tmp.y);
  image.u(half(roi)).copyTo(tmp.u);
  image.v(half(roi)).copyTo(tmp.v);
  cv::Mat bgr;
  cv::cvtColor(i420, bgr, cv::COLOR_YUV2BGR_I420);
  return bgr;
}

void bgr_to_yuv420_region(const cv::Mat& bgr, Yuv420Image& image, const cv::Rect& roi) {
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  Yuv420Image tmp;
  tmp.buffer = i420;
  attach_planes(tmp, roi.width, roi.height);
  cv::Mat y_dst = image.y(roi), u_dst = image.u(half(roi)), v_dst = image.v(half(roi));
  tmp.y.copyTo(y_dst);
  tmp.u.copyTo(u_dst);
  tmp.v.copyTo(v_dst);
}

void paste_yuv420(const Yuv420Image& src, Yuv420Image& dst, int x, int y) {
  const cv::Rect r(x, y, src.width(), src.height());
  cv::Mat y_dst = dst.y(r), u_dst = dst.u(half(r)), v_dst = dst.v(half(r));
  src.y.copyTo(y_dst);
  src.u.copyTo(u_dst);
  src.v.copyTo(v_dst);
}

Yuv420Image oriented_yuv420(const Yuv420Image& image, const FrameOrientation& o) {
  Yuv420Image out = o.transpose ? make_yuv420_image(image.height(), image.width()) : make_yuv420_image(image.width(), image.height());
  const int flip_code = o.flip_x && o.flip_y ? -1 : o.flip_x ? 1 : 0;  // cv::flip: 1 about the y axis, 0 about the x axis
  cv::Mat transposed;
  for (auto [from, to] : {std::pair{&image.y, &out.y}, std::pair{&image.u, &out.u}, std::pair{&image.v, &out.v}}) {
    const cv::Mat* src = from;
    if (o.transpose) {
      cv::transpose(*from, transposed);
      src = &transposed;
    }
    if (o.flip_x || o.flip_y) cv::flip(*src, *to, flip_code);  // into the plane's own rows of out.buffer
    else src->copyTo(*to);
  }
  return out;
}

}  // namespace zsm
