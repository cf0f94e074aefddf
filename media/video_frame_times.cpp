#include "media/video_frame_times.h"

#include <algorithm>
#include <cstdint>

#include "core/error.h"
#include "media/libav_raii.h"
#include "media/stream_decoder.h"
#include "media/video_decoder.h"

namespace zsm {

std::vector<double> decoded_video_frame_times(const std::string& path) {
  VideoDecoderOptions o;
  o.convert_to_bgr = false;
  VideoDecoder dec(path, o);
  std::vector<double> times;
  VideoFrame f;
  while (dec.next(f)) times.push_back(f.pts_seconds);
  return times;
}

VideoClock read_video_clock(const std::string& path) {
  media::StreamDecoder opened(path, AVMEDIA_TYPE_VIDEO, {.threads = 1});
  AVFormatContext* format = opened.format();
  const AVStream* stream = opened.stream();
  VideoClock clock;
  clock.nominal_fps = media::nominal_frame_rate(stream);
  clock.rotation_degrees = media::display_rotation_degrees(stream);
  const auto orientation = media::display_orientation(stream);
  const bool turned = orientation && orientation->transpose;
  clock.width = turned ? opened.codec()->height : opened.codec()->width;
  clock.height = turned ? opened.codec()->width : opened.codec()->height;
  const double tb = av_q2d(stream->time_base);
  const double offset = format->start_time == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(format->start_time) / AV_TIME_BASE;
  std::vector<std::int64_t> pts;
  std::int64_t p = 0;
  bool discarded = false;
  while (opened.next_packet(p, discarded)) {
    if (discarded) continue;
    if (p == AV_NOPTS_VALUE) {
      clock.frame_times = decoded_video_frame_times(path);
      return clock;
    }
    pts.push_back(p);
  }
  std::sort(pts.begin(), pts.end());
  clock.frame_times.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) clock.frame_times[i] = static_cast<double>(pts[i]) * tb - offset;
  return clock;
}

std::vector<double> video_frame_times(const std::string& path) { return read_video_clock(path).frame_times; }

}  // namespace zsm
