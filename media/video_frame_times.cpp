#include "media/video_frame_times.h"

#include <algorithm>
#include <cstdint>

#include "core/error.h"
#include "media/libav_raii.h"
#include "media/stream_decoder.h"
#include "media/video_decoder.h"

namespace zsm {
namespace {

std::vector<double> decoded_times(const std::string& path) {
  VideoDecoderOptions o;
  o.convert_to_bgr = false;
  VideoDecoder dec(path, o);
  std::vector<double> times;
  VideoFrame f;
  while (dec.next(f)) times.push_back(f.pts_seconds);
  return times;
}

}  // namespace

std::vector<double> video_frame_times(const std::string& path) {
  media::StreamDecoder opened(path, AVMEDIA_TYPE_VIDEO, {.threads = 1});
  AVFormatContext* format = opened.format();
  const AVStream* stream = opened.stream();
  const double tb = av_q2d(stream->time_base);
  const double offset = format->start_time == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(format->start_time) / AV_TIME_BASE;
  media::PacketPtr packet = media::make_packet();
  std::vector<std::int64_t> pts;
  for (;;) {
    const int ret = av_read_frame(format, packet.get());
    if (ret == AVERROR_EOF) break;
    if (ret < 0) throw InputError(path, "is truncated or damaged (" + media::av_error_text(ret) + ")");
    const bool ours = packet->stream_index == stream->index;
    const bool discarded = (packet->flags & AV_PKT_FLAG_DISCARD) != 0;  // e.g. cut by an mp4 edit list
    const std::int64_t p = packet->pts;
    av_packet_unref(packet.get());
    if (!ours || discarded) continue;
    if (p == AV_NOPTS_VALUE) return decoded_times(path);
    pts.push_back(p);
  }
  std::sort(pts.begin(), pts.end());
  std::vector<double> times(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) times[i] = static_cast<double>(pts[i]) * tb - offset;
  return times;
}

}  // namespace zsm
