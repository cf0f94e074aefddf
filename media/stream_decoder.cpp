#include "media/stream_decoder.h"

#include <new>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/log.h"

extern "C" {
#include <libavutil/display.h>
#include <libavutil/log.h>
}

namespace zsm::media {
namespace {

// Undecodable packets skipped before a file is given up as damaged.
constexpr int kMaxDamagedPackets = 100;

const char* type_name(AVMediaType type) {
  switch (type) {
    case AVMEDIA_TYPE_AUDIO: return "audio";
    case AVMEDIA_TYPE_VIDEO: return "video";
    case AVMEDIA_TYPE_SUBTITLE: return "subtitle";
    default: return "media";
  }
}

// Whether the first bytes of `path` look like a container FFmpeg knows (judged on content only):
// tells a truncated or damaged media file from something that is not media at all.
bool content_looks_like_media(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> head(1 << 20, 0);
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  const auto n = static_cast<int>(in.gcount());
  if (n <= 0) return false;
  head.resize(static_cast<std::size_t>(n) + AVPROBE_PADDING_SIZE, 0);
  AVProbeData pd{};
  pd.filename = "";
  pd.buf = head.data();
  pd.buf_size = n;
  int score = 0;
  const AVInputFormat* fmt = av_probe_input_format2(&pd, 1, &score);
  return fmt != nullptr && score > AVPROBE_SCORE_EXTENSION;
}

void quiet_libav_once() {
  // libav prints every recoverable glitch to stderr; our errors carry what the user needs. With
  // -v (debug logging) its warnings are kept, for diagnosing odd files.
  static const bool done = [] {
    av_log_set_level(log_level() == LogLevel::kDebug ? AV_LOG_WARNING : AV_LOG_FATAL);
    return true;
  }();
  (void)done;
}

}  // namespace

StreamDecoder::StreamDecoder(const std::string& path, AVMediaType type, const StreamDecoderOptions& options)
    : path_(path), packet_(make_packet()) {
  quiet_libav_once();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a media file");

  AVFormatContext* raw = nullptr;
  int ret = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (ret < 0) {
    if (content_looks_like_media(path))
      throw InputError(path, "is truncated or damaged (" + av_error_text(ret) + "); re-fetch or re-encode it");
    throw InputError(path, "is not a media file FFmpeg can open (" + av_error_text(ret) + ")");
  }
  format_.reset(raw);
  ret = avformat_find_stream_info(format_.get(), nullptr);
  if (ret < 0) throw InputError(path, "is truncated or damaged (" + av_error_text(ret) + "); re-fetch or re-encode it");

  ret = av_find_best_stream(format_.get(), type, -1, -1, nullptr, 0);
  if (ret < 0) throw MissingStreamError(path, std::string("has no ") + type_name(type) + " stream");
  stream_index_ = ret;
  stream_ = format_->streams[stream_index_];
  if (options.watch != AVMEDIA_TYPE_UNKNOWN) {
    const int watched = av_find_best_stream(format_.get(), options.watch, -1, -1, nullptr, 0);
    if (watched >= 0 && watched != stream_index_) {
      watched_index_ = watched;
      watched_.stream = format_->streams[watched];
    }
  }
  // Drop the packets of every other stream at the demuxer.
  for (unsigned i = 0; i < format_->nb_streams; ++i)
    if (static_cast<int>(i) != stream_index_ && static_cast<int>(i) != watched_index_)
      format_->streams[i]->discard = AVDISCARD_ALL;

  const AVCodecID id = stream_->codecpar->codec_id;
  const AVCodec* decoder = avcodec_find_decoder(id);
  if (decoder == nullptr) {
    std::string name = avcodec_get_name(id);
    if (id == AV_CODEC_ID_NONE) {  // a tag the demuxer knows no codec for
      char tag[32];
      std::snprintf(tag, sizeof tag, "0x%04x", stream_->codecpar->codec_tag);
      name = std::string("with tag ") + tag;
    }
    throw InputError(path, "codec " + name + " is not supported by this FFmpeg build; re-encode the " +
                               type_name(type) + " (e.g. ffmpeg -i FILE -c:a pcm_s16le out.wav)");
  }
  codec_.reset(avcodec_alloc_context3(decoder));
  if (!codec_) throw std::bad_alloc();
  ret = avcodec_parameters_to_context(codec_.get(), stream_->codecpar);
  if (ret < 0) throw InputError(path, "has unusable codec parameters (" + av_error_text(ret) + ")");
  codec_->pkt_timebase = stream_->time_base;
  codec_->thread_count = options.threads;
  if (type == AVMEDIA_TYPE_VIDEO) codec_->thread_type = FF_THREAD_FRAME | FF_THREAD_SLICE;
  ret = avcodec_open2(codec_.get(), decoder, nullptr);
  if (ret < 0)
    throw InputError(path, std::string("codec ") + avcodec_get_name(id) + " cannot be opened (" +
                               av_error_text(ret) + ")");
}

bool StreamDecoder::read_and_send() {
  if (input_done_) return false;
  for (;;) {
    const int ret = av_read_frame(format_.get(), packet_.get());
    if (ret < 0) {
      if (ret != AVERROR_EOF)  // a read error before the end of the data: the file ends early
        throw InputError(path_, "is truncated or damaged (" + av_error_text(ret) + ")");
      check_complete();
      // Said once, at the end: what was skipped is missing from what the caller got (audio fills
      // its time with silence).
      if (damaged_packets_ > 0)
        log_warn(path_ + ": " + std::to_string(damaged_packets_) + " packet" + (damaged_packets_ == 1 ? "" : "s") + " of its " +
                 stream_kind() + " stream did not decode and " + (damaged_packets_ == 1 ? "was" : "were") + " skipped");
      avcodec_send_packet(codec_.get(), nullptr);  // enter draining mode
      input_done_ = true;
      return true;
    }
    if (packet_->stream_index != stream_index_) {
      if (packet_->stream_index == watched_index_) note_watched(*packet_);
      av_packet_unref(packet_.get());
      continue;
    }
    last_packet_corrupt_ = (packet_->flags & AV_PKT_FLAG_CORRUPT) != 0;
    if (last_packet_corrupt_) ++corrupt_packets_;
    if (packet_->pts != AV_NOPTS_VALUE) {
      const std::int64_t end = packet_->pts + std::max<std::int64_t>(packet_->duration, 0);
      if (end > last_packet_end_) last_packet_end_ = end;
    }
    const int sent = avcodec_send_packet(codec_.get(), packet_.get());
    av_packet_unref(packet_.get());
    if (sent < 0 && sent != AVERROR(EAGAIN)) {
      skip_damaged(sent);
      continue;
    }
    return true;
  }
}

bool StreamDecoder::next_packet(std::int64_t& pts, bool& discarded) {
  for (;;) {
    const int ret = av_read_frame(format_.get(), packet_.get());
    if (ret < 0) {
      if (ret != AVERROR_EOF) throw InputError(path_, "is truncated or damaged (" + av_error_text(ret) + ")");
      check_complete();
      return false;
    }
    if (packet_->stream_index != stream_index_) {
      if (packet_->stream_index == watched_index_) note_watched(*packet_);
      av_packet_unref(packet_.get());
      continue;
    }
    last_packet_corrupt_ = (packet_->flags & AV_PKT_FLAG_CORRUPT) != 0;
    if (last_packet_corrupt_) ++corrupt_packets_;
    pts = packet_->pts;
    discarded = (packet_->flags & AV_PKT_FLAG_DISCARD) != 0;
    if (pts != AV_NOPTS_VALUE) {
      const std::int64_t end = pts + std::max<std::int64_t>(packet_->duration, 0);
      if (end > last_packet_end_) last_packet_end_ = end;
    }
    av_packet_unref(packet_.get());
    return true;
  }
}

void StreamDecoder::note_watched(const AVPacket& packet) {
  if ((packet.flags & AV_PKT_FLAG_DISCARD) != 0) return;
  if (packet.pts == AV_NOPTS_VALUE) {
    watched_.all_timed = false;
    return;
  }
  if (watched_.first_pts == AV_NOPTS_VALUE || packet.pts < watched_.first_pts) watched_.first_pts = packet.pts;
  const std::int64_t end = packet.pts + std::max<std::int64_t>(packet.duration, 0);
  if (watched_.end_pts == AV_NOPTS_VALUE || end > watched_.end_pts) watched_.end_pts = end;
}

namespace {

// A RIFF/WAVE file that does not state its data's length: RIFF and data chunk sizes both
// 0xFFFFFFFF ("unknown", what ffmpeg writes when its output cannot seek, a pipe), or a data size
// of 0 (a writer that never went back to fill it in: killed, or streaming, as Python's wave module
// leaves its header until close). The demuxer reads such data to the end of the file, and this
// only excuses the short last read there. Its chunks before the data are looked for in the first
// 64 KiB.
bool is_wav_of_unstated_length(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> h(64 * 1024);
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  const auto n = static_cast<std::size_t>(in.gcount());
  const auto le32 = [&](std::size_t at) {
    return h[at] | (h[at + 1] << 8) | (h[at + 2] << 16) | (static_cast<std::uint32_t>(h[at + 3]) << 24);
  };
  if (n < 12 || std::memcmp(h.data(), "RIFF", 4) != 0 || std::memcmp(h.data() + 8, "WAVE", 4) != 0) return false;
  const bool riff_unknown = le32(4) == 0xFFFFFFFFu;
  for (std::size_t at = 12; at + 8 <= n;) {
    const std::uint32_t size = le32(at + 4);
    if (std::memcmp(h.data() + at, "data", 4) == 0) return (riff_unknown && size == 0xFFFFFFFFu) || size == 0;
    at += 8 + static_cast<std::size_t>(size) + (size & 1);
  }
  return false;
}

}  // namespace

namespace {

const std::int32_t* display_matrix(const AVStream* stream) {
#if LIBAVFORMAT_VERSION_MAJOR >= 61  // FFmpeg 7 moved stream side data into codecpar
  const AVPacketSideData* side = av_packet_side_data_get(stream->codecpar->coded_side_data, stream->codecpar->nb_coded_side_data,
                                                         AV_PKT_DATA_DISPLAYMATRIX);
  return side != nullptr ? reinterpret_cast<const std::int32_t*>(side->data) : nullptr;
#else
  return reinterpret_cast<const std::int32_t*>(av_stream_get_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, nullptr));
#endif
}

}  // namespace

int display_rotation_degrees(const AVStream* stream) {
  const std::int32_t* matrix = display_matrix(stream);
  if (matrix == nullptr) return 0;
  const double degrees = av_display_rotation_get(matrix);
  if (!std::isfinite(degrees)) return 0;
  const long whole = std::lround(degrees);
  return static_cast<int>(((whole % 360) + 360) % 360);
}

std::optional<FrameOrientation> display_orientation(const AVStream* stream) {
  const std::int32_t* matrix = display_matrix(stream);
  return matrix != nullptr ? orientation_of_display_matrix(matrix) : std::optional<FrameOrientation>(FrameOrientation{});
}

double nominal_frame_rate(const AVStream* s) {
  if (s->avg_frame_rate.num > 0 && s->avg_frame_rate.den > 0) return av_q2d(s->avg_frame_rate);
  if (s->r_frame_rate.num > 0 && s->r_frame_rate.den > 0) return av_q2d(s->r_frame_rate);
  return 0.0;
}

std::optional<std::pair<double, double>> StreamDecoder::declared_span() const {
  if (format_->duration_estimation_method != AVFMT_DURATION_FROM_STREAM) return std::nullopt;  // not estimated
  if (stream_->duration != AV_NOPTS_VALUE && stream_->duration > 0) {
    const double tb = av_q2d(stream_->time_base);
    const std::int64_t start = stream_->start_time == AV_NOPTS_VALUE ? 0 : stream_->start_time;
    return std::pair{static_cast<double>(start) * tb, static_cast<double>(start + stream_->duration) * tb};
  }
  if (format_->nb_streams == 1 && format_->duration != AV_NOPTS_VALUE && format_->duration > 0) {
    // Containers such as Matroska state only the whole file's length; with one stream that is
    // this stream's (with several, another stream may legitimately run longer).
    const double start = format_->start_time == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(format_->start_time) / AV_TIME_BASE;
    return std::pair{start, start + static_cast<double>(format_->duration) / AV_TIME_BASE};
  }
  return std::nullopt;
}

std::optional<double> StreamDecoder::declared_end_seconds() const {
  const auto declared = declared_span();
  if (!declared) return std::nullopt;
  double end = declared->second;
  if (format_->start_time != AV_NOPTS_VALUE) end -= static_cast<double>(format_->start_time) / AV_TIME_BASE;
  return end;
}

void StreamDecoder::check_complete() const {
  // The demuxer reached the end of the file. When the header states the stream's length exactly
  // (not estimated from the bit rate) and the packets stop well short of it, or the last read was
  // short, the file was cut off.
  // A short last read is where the stream ends when the header states no length: ffmpeg writes a
  // WAV to a pipe with sizes of 0xFFFFFFFF, and its last block is whatever is left.
  const bool short_end_only = corrupt_packets_ == 1 && last_packet_corrupt_ && is_wav_of_unstated_length(path_);
  if (corrupt_packets_ > 0 && !short_end_only) throw InputError(path_, "is truncated or damaged (the data ends inside a packet)");
  if (last_packet_end_ == AV_NOPTS_VALUE) return;
  const auto declared = declared_span();
  if (!declared) return;
  const auto [declared_start, declared_end] = *declared;
  const double tb = av_q2d(stream_->time_base);
  const double got_end = static_cast<double>(last_packet_end_) * tb;
  const double tolerance = std::max(0.5, 0.02 * (declared_end - declared_start));
  if (got_end + tolerance < declared_end) {
    char detail[128];
    std::snprintf(detail, sizeof detail, "its header says %.2f s, the data ends at %.2f s", declared_end - declared_start,
                  got_end - declared_start);
    throw InputError(path_, std::string("is truncated or damaged (") + detail + "); re-fetch or re-encode it");
  }
}

bool StreamDecoder::next(AVFrame* frame) {
  if (decoder_done_) return false;
  for (;;) {
    const int ret = avcodec_receive_frame(codec_.get(), frame);
    if (ret == 0) return true;
    if (ret == AVERROR_EOF) {
      decoder_done_ = true;
      return false;
    }
    if (ret == AVERROR(EAGAIN)) {
      if (!read_and_send()) {
        decoder_done_ = true;
        return false;
      }
      continue;
    }
    skip_damaged(ret);
  }
}

void StreamDecoder::skip_damaged(int error) {
  // Out of memory is this machine's problem, not the file's.
  if (error == AVERROR(ENOMEM)) throw std::bad_alloc();
  // A packet the decoder refuses is skipped, as the ffmpeg CLI skips it, whatever the decoder's word
  // for it (mostly INVALIDDATA; the AAC decoder says EPERM or "patches welcome" for damaged data).
  if (++damaged_packets_ <= kMaxDamagedPackets) return;
  throw InputError(path_, "has more than " + std::to_string(kMaxDamagedPackets) + " packets in its " + stream_kind() +
                              " stream that do not decode (the last: " + av_error_text(error) +
                              "): it is damaged, or uses what this FFmpeg cannot decode; re-fetch or re-encode it");
}

std::string StreamDecoder::stream_kind() const {
  const char* kind = av_get_media_type_string(stream_->codecpar->codec_type);
  return kind ? kind : "media";
}

double StreamDecoder::frame_seconds(const AVFrame* frame) const {
  std::int64_t ts = frame->best_effort_timestamp;
  if (ts == AV_NOPTS_VALUE) ts = frame->pts;
  if (ts == AV_NOPTS_VALUE) return std::numeric_limits<double>::quiet_NaN();
  return seconds_of(stream_, ts);
}

double StreamDecoder::seconds_of(const AVStream* stream, std::int64_t ts) const {
  double t = static_cast<double>(ts) * av_q2d(stream->time_base);
  if (format_->start_time != AV_NOPTS_VALUE) t -= static_cast<double>(format_->start_time) / AV_TIME_BASE;
  return t;
}

double stream_duration_seconds(const AVFormatContext* format, const AVStream* s) {
  if (s->duration != AV_NOPTS_VALUE && s->duration > 0) return static_cast<double>(s->duration) * av_q2d(s->time_base);
  if (format->duration != AV_NOPTS_VALUE && format->duration > 0) return static_cast<double>(format->duration) / AV_TIME_BASE;
  return 0.0;
}

double StreamDecoder::start_seconds() const {
  if (stream_->start_time == AV_NOPTS_VALUE) return 0.0;
  double t = static_cast<double>(stream_->start_time) * av_q2d(stream_->time_base);
  if (format_->start_time != AV_NOPTS_VALUE) t -= static_cast<double>(format_->start_time) / AV_TIME_BASE;
  return t;
}

}  // namespace zsm::media
