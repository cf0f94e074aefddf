#pragma once
// Reading the best audio stream of any file FFmpeg handles as mono float chunks, one decoded frame at
// a time (memory stays bounded however long the file): the decode loop and libswresample set-up
// behind decode_audio, as a pull interface for streaming users (the renderer's audio track).
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace zsm {

class AudioReader {
 public:
  // Opens the file and decodes up to its first audio frame, so that sample_rate() and
  // start_seconds() are known. `target_rate` 0 = the stream's native rate. Throws zsm::InputError
  // as decode_audio does (MissingStreamError for a file without audio).
  explicit AudioReader(const std::string& path, int target_rate = 0) : AudioReader(path, target_rate, false) {}
  // With `watch_video`, the same read of the file also hands over the video stream's packets (not
  // decoded) for video_packets().
  AudioReader(const std::string& path, int target_rate, bool watch_video);
  ~AudioReader();
  AudioReader(const AudioReader&) = delete;
  AudioReader& operator=(const AudioReader&) = delete;

  // Appends the next mono samples ([-1, 1], the channels' mean) to `out`; false at the end (and
  // nothing appended). Throws InputError "is truncated or damaged" mid-stream, and "has a sample
  // that is not a number (NaN or infinity) at T s" (T in the file's time) for a float file that
  // holds one: every feature over it, and any encoded audio, would be garbage.
  bool read(std::vector<float>& out);

  int sample_rate() const;       // of the samples read() gives
  int native_sample_rate() const;
  double start_seconds() const;  // time of the first sample, relative to the container's start
  const std::string& path() const;

  // What the demuxer has handed so far of the video stream (watch_video; all of it once read()
  // returned false).
  struct VideoPackets {
    bool has_stream = false;  // the file has a video stream
    bool all_timed = true;    // each of its packets carried a presentation time (MPEG-PS's may not)
    // Its first frame's presentation time (the smallest of its packets', B-frames reordered,
    // edit-list pre-roll left out), relative to the container's start as VideoFrame::pts_seconds.
    std::optional<double> first_seconds;
    double duration_seconds = 0;  // as VideoDecoder::duration_seconds
  };
  VideoPackets video_packets() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
