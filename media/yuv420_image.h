#pragma once
// An 8-bit YUV 4:2:0 planar image (FFmpeg's yuv420p, "I420") in one contiguous buffer, with OpenCV
// headers on its three planes, and conversions of a rectangle of it to and from BGR. The render
// path keeps video frames in this form from the decoder to the encoder and converts only the
// rectangles it draws into, so the rest of each frame stays bit-for-bit the decoded source.
#include <opencv2/core.hpp>

#include "media/frame_orientation.h"

namespace zsm {

struct Yuv420Image {
  cv::Mat buffer;  // (height * 3 / 2, width) CV_8UC1: the Y plane, then U, then V (OpenCV's I420)
  cv::Mat y;       // (height, width)
  cv::Mat u, v;    // (height / 2, width / 2)

  int width() const { return y.cols; }
  int height() const { return y.rows; }
  bool empty() const { return buffer.empty(); }
};

// A new image of even width x height (throws std::invalid_argument when odd or not positive).
Yuv420Image make_yuv420_image(int width, int height);
// The same, filled with the YUV of a BGR colour (BT.601 limited range, as the conversions below).
Yuv420Image make_yuv420_image(int width, int height, const cv::Scalar& bgr);
Yuv420Image clone(const Yuv420Image& image);

// `r` grown to even x, y, width and height and clipped to a width x height image (both even); empty
// when it does not meet the image.
cv::Rect even_aligned_rect(const cv::Rect& r, int width, int height);

// The pixels of `roi` (even-aligned: see even_aligned_rect) as BGR, with OpenCV's I420 conversion
// (BT.601 limited range).
cv::Mat yuv420_region_to_bgr(const Yuv420Image& image, const cv::Rect& roi);
// Writes a BGR image of roi's size back into `roi` of the image (the inverse conversion).
void bgr_to_yuv420_region(const cv::Mat& bgr, Yuv420Image& image, const cv::Rect& roi);

// Copies `src` into `dst` with its top-left corner at (x, y) (both even; src must fit).
void paste_yuv420(const Yuv420Image& src, Yuv420Image& dst, int x, int y);

// The image transposed and mirrored as `o` says (a transpose swaps width and height): a video
// frame turned by its display matrix's orientation (VideoDecoder::orientation) is the picture
// players show.
Yuv420Image oriented_yuv420(const Yuv420Image& image, const FrameOrientation& o);

}  // namespace zsm
