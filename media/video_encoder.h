#pragma once
// Writing an mp4 with libav*: H.264 video (libx264) from BGR cv::Mat frames, and optionally an
// AAC audio track, interleaved as the frames come. RAII: the file is complete after finish();
// a writer destroyed without finish() removes its temporary file.
#include <cstddef>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace zsm {

struct Mp4Settings {
  int width = 1280;   // even
  int height = 720;   // even
  int fps = 15;
  int crf = 23;                     // x264 constant rate factor
  std::string preset = "veryfast";  // x264 preset
  int audio_sample_rate = 0;        // 0: no audio track
  int audio_bitrate = 96000;
};

class Mp4Writer {
 public:
  // Writes to path + ".tmp", renamed to `path` by finish(). Throws zsm::Error naming the file.
  Mp4Writer(const std::string& path, const Mp4Settings& settings);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Queues mono audio ([-1, 1], at settings.audio_sample_rate); it is encoded alongside the frames.
  void add_audio(const float* samples, std::size_t count);
  // One video frame: CV_8UC3 BGR of width x height.
  void add_frame(const cv::Mat& bgr);
  // Encodes what is left (audio beyond the last frame too), writes the trailer, renames the file.
  void finish();

  std::size_t frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
