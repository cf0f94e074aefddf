#pragma once
// The render graph's encoder (serial, frames in order): H.264 + AAC mp4 through media/Mp4Writer,
// with the audio track cut to the rendered frames: the audio that plays at the first frame's time
// starts at output time 0, and the audio ends with the last frame (silence where the audio is
// shorter than the video).
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "media/audio_reader.h"
#include "media/video_encoder.h"
#include "nodes/render_frame.h"

namespace zsm {

enum class RenderAudioClock {
  kSourceContainer,  // the audio shares the video's container clock (the video's own audio track)
  kPoseClock,        // pose time 0 is the audio file's time `pose_time_origin` (a separate speech file for the poses)
};

struct RenderEncodeStats {
  std::size_t frames = 0;
  double video_seconds = 0;
  double audio_seconds = 0;         // audio written (source samples plus silence)
  double audio_silence_seconds = 0; // of which silence: the audio started late or ended early
  // Audio past the video's end, cut there (counted up to kMaxCutCounted seconds: a long file is not
  // decoded to its end to say so).
  double audio_cut_seconds = 0;
  static constexpr double kMaxCutCounted = 60;
};

class RenderEncodeNode {
 public:
  // `audio` may be null (a silent video). Creates <out>.tmp; finish() renames it to `out`, and
  // destroying the node without finish() removes it.
  // kPoseClock: pose time 0 is the audio file's container time `pose_time_origin` (0 for a speech
  // file; a recording's first video frame, where raw ingest's poses and features start).
  RenderEncodeNode(const std::string& out, const Mp4Settings& settings, std::unique_ptr<AudioReader> audio,
                   RenderAudioClock clock, double pose_time_origin = 0);
  ~RenderEncodeNode();

  void operator()(const RenderFrame& frame);
  RenderEncodeStats finish();

 private:
  void feed_audio_until(double output_seconds);

  Mp4Writer writer_;
  std::unique_ptr<AudioReader> audio_;
  RenderAudioClock clock_;
  double pose_time_origin_ = 0;
  int rate_ = 0;
  bool aligned_ = false;
  std::int64_t skip_ = 0;           // source samples still to drop before output time 0
  std::int64_t fed_ = 0;            // samples handed to the writer
  std::int64_t silence_ = 0;
  bool audio_done_ = false;
  std::vector<float> buffer_;
  std::size_t buffer_pos_ = 0;
  RenderEncodeStats stats_;
};

}  // namespace zsm
