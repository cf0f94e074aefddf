#pragma once
// Encoding mono float audio with libav*: whole files (mp3 with libmp3lame, m4a with AAC, wav), and
// an audio stream inside a muxer that other encoders share (the mp4 writer's AAC track).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

struct AVFormatContext;

namespace zsm {

// Writes `samples` (mono, [-1, 1]) to `path`; the extension picks the format: .mp3 (libmp3lame),
// .m4a (AAC in MP4), .wav (PCM s16). Written to path + ".tmp" and renamed. Throws zsm::Error
// naming the file and libav's reason.
void write_audio_file(const std::string& path, const std::vector<float>& samples, int sample_rate,
                      int bitrate = 64000);

namespace media {

// One mono audio stream added to an output muxer. Construct after avformat_alloc_output_context2
// and before avformat_write_header; push samples, then finish() before av_write_trailer.
class AudioStreamEncoder {
 public:
  // `encoder`: an FFmpeg encoder name ("libmp3lame", "aac", "pcm_s16le").
  AudioStreamEncoder(AVFormatContext* muxer, const std::string& encoder, int sample_rate, int bitrate,
                     const std::string& path_for_messages);
  ~AudioStreamEncoder();
  AudioStreamEncoder(const AudioStreamEncoder&) = delete;
  AudioStreamEncoder& operator=(const AudioStreamEncoder&) = delete;

  // Queues samples without encoding them yet (see encode_until).
  void queue(const float* samples, std::size_t count);
  // Queues samples and encodes every whole codec frame, writing their packets.
  void push(const float* samples, std::size_t count);
  // Encodes the queued samples up to `seconds` of stream time (for interleaving with video).
  void encode_until(double seconds);
  // Pads and encodes the rest, flushes the encoder.
  void finish();
  // Samples handed to the encoder so far, in seconds.
  double seconds_encoded() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace media
}  // namespace zsm
