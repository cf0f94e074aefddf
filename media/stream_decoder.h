#pragma once
// The one libav decode loop (FFmpeg doc/examples/demux_decode.c) behind a pull interface:
// open input -> find stream info -> best stream of a type -> decoder from its parameters -> open;
// then read packet -> send packet -> receive frames until EAGAIN, and at the end flush the decoder
// with a null packet. The audio and video decoders both use this; nothing else talks to libavcodec.
// Every failure a user can cause is a zsm::InputError naming the file.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "media/frame_orientation.h"
#include "media/libav_raii.h"

namespace zsm::media {

struct StreamDecoderOptions {
  int threads = 0;  // decoder threads; 0 = let FFmpeg choose (one per core)
  // Also demux the best stream of this type, without decoding it, for its first presentation
  // time (see StreamDecoder::watched()): the audio pass of raw ingest learns the video's clock
  // in the same read of the file. AVMEDIA_TYPE_UNKNOWN: none.
  AVMediaType watch = AVMEDIA_TYPE_UNKNOWN;
};

// What the demuxer has handed so far of the watched stream (StreamDecoderOptions::watch).
struct WatchedStream {
  const AVStream* stream = nullptr;  // null: the file has no stream of that type
  // The smallest presentation time of its packets the demuxer did not mark to be discarded (an
  // mp4 edit list), in its time base: in presentation order (B-frames reordered), its first frame.
  std::int64_t first_pts = AV_NOPTS_VALUE;
  // The largest presentation time + duration of those packets: where its last frame ends, which a
  // variable-frame-rate file's header may put earlier.
  std::int64_t end_pts = AV_NOPTS_VALUE;
  bool all_timed = true;  // every such packet carried a presentation time (MPEG-PS packets may not)
};

class StreamDecoder {
 public:
  // Throws InputError: cannot open / not a media file, codec not supported by this FFmpeg build;
  // MissingStreamError (an InputError) when there is no stream of `type` ("has no audio stream").
  StreamDecoder(const std::string& path, AVMediaType type, const StreamDecoderOptions& options = {});
  StreamDecoder(const StreamDecoder&) = delete;
  StreamDecoder& operator=(const StreamDecoder&) = delete;

  // Fills `frame` with the next decoded frame (unreferencing what it held); false at the end.
  // Throws InputError "is truncated or damaged" when the decoder or demuxer fails mid-stream.
  bool next(AVFrame* frame);

  // Demuxes without decoding (do not mix with next()): the stream's next packet's presentation
  // time in the stream's time base (AV_NOPTS_VALUE when it carries none) and whether the demuxer
  // marked it to be discarded (an mp4 edit list); false at the end, after the completeness check
  // next() makes. Throws InputError "is truncated or damaged" as next() does.
  bool next_packet(std::int64_t& pts, bool& discarded);

  const std::string& path() const { return path_; }
  AVFormatContext* format() const { return format_.get(); }
  AVCodecContext* codec() const { return codec_.get(); }
  AVStream* stream() const { return stream_; }
  // A frame's best-effort presentation time in seconds, relative to the container's start time
  // (as the ffmpeg CLI counts), so a stream that starts late has a first time > 0. NaN when the
  // frame carries no timestamp at all.
  double frame_seconds(const AVFrame* frame) const;
  // The stream's start time in seconds, relative to the container's start (0 when unknown).
  double start_seconds() const;
  // Where the header says the stream ends (its start plus its duration; with one stream, the
  // container's length), in seconds relative to the container's start as frame_seconds counts;
  // nullopt when the header does not say or the length is an estimate (from the bit rate).
  std::optional<double> declared_end_seconds() const;
  // Count of packets the demuxer read for this stream that the decoder rejected.
  int damaged_packets() const { return damaged_packets_; }
  // The watched stream's packets read so far (all of them once next() has returned false).
  const WatchedStream& watched() const { return watched_; }
  // `ts` of `stream` (in its time base) in seconds relative to the container's start, as
  // frame_seconds counts.
  double seconds_of(const AVStream* stream, std::int64_t ts) const;

 private:
  bool read_and_send();  // false when there is nothing more to send
  void check_complete() const;  // at the demuxer's end: throws when the file was cut off
  void skip_damaged(int error);  // a decode error: counted and skipped, or thrown past the limit
  std::string stream_kind() const;  // "audio", "video", ... for messages
  // (start, end) of the stream as its header states them, in seconds of the stream's own clock.
  std::optional<std::pair<double, double>> declared_span() const;
  void note_watched(const AVPacket& packet);

  std::string path_;
  FormatContextPtr format_;
  CodecContextPtr codec_;
  PacketPtr packet_;
  AVStream* stream_ = nullptr;
  int stream_index_ = -1;
  bool input_done_ = false;   // demuxer at EOF and flush packet sent
  bool decoder_done_ = false; // decoder returned AVERROR_EOF
  int damaged_packets_ = 0;
  int corrupt_packets_ = 0;
  bool last_packet_corrupt_ = false;  // the last packet read of this stream
  std::int64_t last_packet_end_ = AV_NOPTS_VALUE;  // max pts + duration read, stream time base
  int watched_index_ = -1;
  WatchedStream watched_;
};

// A video stream's nominal frame rate: its average frame rate, else its real base rate; 0 when
// neither is known.
double nominal_frame_rate(const AVStream* stream);
// A stream's duration in seconds: its own, else the container's; 0 when unknown.
double stream_duration_seconds(const AVFormatContext* format, const AVStream* stream);
// The rotation a video stream's display matrix asks players for, counterclockwise in degrees as
// ffprobe prints it (av_display_rotation_get), to the nearest whole degree in [0, 360); 0 without one.
int display_rotation_degrees(const AVStream* stream);
// How the stream's frames turn into the picture players show (media/frame_orientation.h):
// identity without a display matrix, nullopt for one that is no quarter turn or mirror.
std::optional<FrameOrientation> display_orientation(const AVStream* stream);

}  // namespace zsm::media
