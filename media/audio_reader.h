#pragma once
// Reading the best audio stream of any file FFmpeg handles as mono float chunks, one decoded frame at
// a time (memory stays bounded however long the file): the decode loop and libswresample set-up
// behind decode_audio, as a pull interface for streaming users (the renderer's audio track).
#include <memory>
#include <string>
#include <vector>

namespace zsm {

class AudioReader {
 public:
  // Opens the file and decodes up to its first audio frame, so that sample_rate() and
  // start_seconds() are known. `target_rate` 0 = the stream's native rate. Throws zsm::InputError
  // as decode_audio does (MissingStreamError for a file without audio).
  explicit AudioReader(const std::string& path, int target_rate = 0);
  ~AudioReader();
  AudioReader(const AudioReader&) = delete;
  AudioReader& operator=(const AudioReader&) = delete;

  // Appends the next mono samples ([-1, 1], the channels' mean) to `out`; false at the end (and
  // nothing appended). Throws InputError "is truncated or damaged" mid-stream.
  bool read(std::vector<float>& out);

  int sample_rate() const;       // of the samples read() gives
  int native_sample_rate() const;
  double start_seconds() const;  // time of the first sample, relative to the container's start
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
