#pragma once
// Writing an mp4 with libav*: H.264 video (libx264) from BGR cv::Mat frames, and optionally an
// AAC audio track, interleaved as the frames come. RAII: the file is complete after finish();
// a writer destroyed without finish() removes its temporary file.
#include <cstddef>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "media/yuv420_image.h"

namespace zsm {

struct Mp4Settings {
  int width = 1280;   // even
  int height = 720;   // even
  int fps = 15;
  int crf = 23;                     // x264 constant rate factor
  std::string preset = "veryfast";  // x264 preset
  int audio_sample_rate = 0;        // 0: no audio track
  int audio_bitrate = 96000;
  int threads = 1;          // x264 threads; 0 = FFmpeg's choice (about 1.5 per core, as the ffmpeg CLI)
  bool faststart = false;   // index (moov) at the front, so browsers play before the whole file is loaded
  // Ticks per second of the timestamps the timed add_frame takes (variable frame rates); 0 = fps.
  int time_base = 0;
  // Colour tags written into the stream (AVColorSpace / AVColorPrimaries / AVColorTransferCharacteristic
  // values; 2 = unspecified), e.g. copied from the source a render draws on.
  int colour_space = 2, colour_primaries = 2, colour_transfer = 2;
};

class Mp4Writer {
 public:
  // Writes to partial_path(path), renamed to `path` by finish(). Throws zsm::Error naming the file.
  Mp4Writer(const std::string& path, const Mp4Settings& settings);
  // Where the mp4 for `path` is written until it is complete: path + ".tmp".
  static std::string partial_path(const std::string& path);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Queues mono audio ([-1, 1], at settings.audio_sample_rate); it is encoded alongside the frames.
  void add_audio(const float* samples, std::size_t count);
  // One video frame: CV_8UC3 BGR of width x height, at frames_written() / fps.
  void add_frame(const cv::Mat& bgr);
  // One yuv420p frame of width x height shown from `pts_seconds` for `duration_seconds` (variable
  // frame rates: set time_base). Timestamps must increase; audio is interleaved up to the frame's end.
  void add_frame(const Yuv420Image& frame, double pts_seconds, double duration_seconds);
  // Encodes what is left (audio beyond the last frame too), writes the trailer, renames the file.
  void finish();

  std::size_t frames_written() const;
  // End of the last frame written (its timestamp plus its duration), in seconds.
  double video_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
