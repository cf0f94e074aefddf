#pragma once
// Decoding the video frames of any file FFmpeg handles, as BGR cv::Mat with presentation
// timestamps (variable frame rates and late-starting streams are handled by timestamps).
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "media/frame_orientation.h"

#include "media/yuv420_image.h"

namespace zsm {

struct VideoFrame {
  cv::Mat bgr;             // CV_8UC3, height x width; empty when decoding without conversion
  Yuv420Image yuv;         // with VideoDecoderOptions::yuv420 instead of bgr
  double pts_seconds = 0;  // presentation time in seconds, from the stream's time base, relative to
                           // the container's start (as ffmpeg counts): > 0 when the video starts late
};

struct VideoDecoderOptions {
  int threads = 0;          // decoder threads; 0 = one per core, as the ffmpeg CLI does
  bool convert_to_bgr = true;  // false: decode only (frame.bgr left empty), for benchmarking
  // true: frame.yuv holds the frame as yuv420p, limited range (copied when the stream is yuv420p,
  // converted otherwise), cropped to even width and height; frame.bgr is left empty.
  bool yuv420 = false;
};

// The stream's colour tags (AVColorSpace, AVColorPrimaries, AVColorTransferCharacteristic values;
// 2 = unspecified), for an encoder to label its output as the source was labelled.
struct VideoColourTags {
  int space = 2, primaries = 2, transfer = 2;
};

// True when `m` starts its allocation and one more row of it follows its last row: what the
// decoder gives every frame it converts, since libswscale's SIMD stores may run past the last pixel.
bool has_spare_row(const cv::Mat& m);

class VideoDecoder {
 public:
  // Throws zsm::InputError naming the file ("has no video stream", "is not a media file ...",
  // "codec X is not supported by this FFmpeg build").
  explicit VideoDecoder(const std::string& path);
  VideoDecoder(const std::string& path, const VideoDecoderOptions& options);
  ~VideoDecoder();
  VideoDecoder(VideoDecoder&&) noexcept;
  VideoDecoder& operator=(VideoDecoder&&) noexcept;

  // The next frame in presentation order; false at the end. Throws InputError "is truncated or
  // damaged" when decoding fails mid-stream.
  bool next(VideoFrame& frame);

  double nominal_fps() const;       // the stream's average (else real base) frame rate; 0 if unknown
  int width() const;
  int height() const;
  double duration_seconds() const;  // stream duration, else container duration; 0 if unknown
  // Where the header says the video stream ends, on the clock of VideoFrame::pts_seconds: the end
  // of its last frame, which the packets do not give (media::StreamDecoder::declared_end_seconds).
  std::optional<double> declared_end_seconds() const;
  // The rotation the file's display matrix asks players for, counterclockwise in whole degrees in
  // [0, 360) as ffprobe prints it (media::display_rotation_degrees); phones store portrait video
  // this way. Frames are given as stored, unturned: orientation() says how to turn them
  // (oriented_yuv420), nullopt for a matrix that is no quarter turn or mirror.
  int rotation_degrees() const;
  std::optional<FrameOrientation> orientation() const;
  VideoColourTags colour_tags() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
