#include "media/video_encoder.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "core/error.h"
#include "media/audio_encoder.h"
#include "media/libav_raii.h"

extern "C" {
#include <libavutil/opt.h>
}

namespace zsm {

struct Mp4Writer::Impl {
  std::string path, tmp;
  Mp4Settings settings;
  media::OutputFormatContextPtr muxer;
  AVStream* video_stream = nullptr;
  media::CodecContextPtr video;
  media::SwsContextPtr sws;
  media::FramePtr frame;
  media::PacketPtr packet;
  std::optional<media::AudioStreamEncoder> audio;
  std::int64_t next_pts = 0;       // frames sent so far
  std::int64_t last_pts = -1;      // ticks of time_base
  std::int64_t end_ticks = 0;      // end of the last frame sent
  int ticks = 0;                   // ticks per second of the codec time base
  std::map<std::int64_t, std::int64_t> durations;  // pts -> duration of frames still in the encoder
  bool finished = false;

  // Sends m.frame (already filled) at `pts` for `duration` ticks.
  void send(std::int64_t pts, std::int64_t duration) {
    if (pts <= last_pts) pts = last_pts + 1;
    duration = std::max<std::int64_t>(1, duration);
    frame->pts = pts;
    durations[pts] = duration;
    last_pts = pts;
    end_ticks = pts + duration;
    ++next_pts;
    check_av_send(avcodec_send_frame(video.get(), frame.get()));
    write_packets();
    if (audio) audio->encode_until(static_cast<double>(end_ticks) / ticks);
  }
  void check_av_send(int ret) { media::check_av(ret, path, "video encoding failed"); }

  void write_packets() {
    while (true) {
      const int ret = avcodec_receive_packet(video.get(), packet.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      media::check_av(ret, path, "video encoding failed");
      // Each packet lasts as long as its frame was given, so the last frame has a length too.
      const auto d = durations.find(packet->pts);
      if (d != durations.end()) {
        packet->duration = d->second;
        durations.erase(d);
      } else if (packet->duration <= 0) {
        packet->duration = std::max(1, ticks / settings.fps);
      }
      av_packet_rescale_ts(packet.get(), video->time_base, video_stream->time_base);
      packet->stream_index = video_stream->index;
      media::check_av(av_interleaved_write_frame(muxer.get(), packet.get()), path, "writing a video packet failed");
    }
  }
};

std::string Mp4Writer::partial_path(const std::string& path) { return path + ".tmp"; }

Mp4Writer::Mp4Writer(const std::string& path, const Mp4Settings& settings) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // x264 and the AAC encoder report statistics at info level: keep stderr to warnings and errors.
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  m.path = path;
  m.tmp = partial_path(path);
  m.settings = settings;
  if (settings.width <= 0 || settings.height <= 0 || settings.width % 2 || settings.height % 2)
    throw Error(path + ": video size must be positive and even, got " + std::to_string(settings.width) + "x" +
                std::to_string(settings.height));
  AVFormatContext* raw = nullptr;
  media::check_av(avformat_alloc_output_context2(&raw, nullptr, "mp4", m.tmp.c_str()), path, "cannot create the mp4 muxer");
  m.muxer.reset(raw);
  m.muxer->flags |= AVFMT_FLAG_BITEXACT;

  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw Error(path + ": this FFmpeg build has no libx264 encoder");
  m.video_stream = avformat_new_stream(m.muxer.get(), nullptr);
  if (!m.video_stream) throw std::bad_alloc();
  m.video.reset(avcodec_alloc_context3(codec));
  if (!m.video) throw std::bad_alloc();
  m.video->width = settings.width;
  m.video->height = settings.height;
  m.video->pix_fmt = AV_PIX_FMT_YUV420P;
  if (settings.fps <= 0 || settings.time_base < 0) throw Error(path + ": frame rate and time base must be positive");
  m.ticks = settings.time_base > 0 ? settings.time_base : settings.fps;
  m.video->time_base = AVRational{1, m.ticks};
  m.video->framerate = AVRational{settings.fps, 1};
  m.video->gop_size = 2 * settings.fps;
  // Synthetic intervals are encoded in parallel with one thread each (reproducible output); a
  // render asks for FFmpeg's choice.
  m.video->thread_count = settings.threads;
  m.video->colorspace = static_cast<AVColorSpace>(settings.colour_space);
  m.video->color_primaries = static_cast<AVColorPrimaries>(settings.colour_primaries);
  m.video->color_trc = static_cast<AVColorTransferCharacteristic>(settings.colour_transfer);
  m.video->color_range = AVCOL_RANGE_MPEG;
  if (m.muxer->oformat->flags & AVFMT_GLOBALHEADER) m.video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.video->priv_data, "preset", settings.preset.c_str(), 0);
  av_opt_set(m.video->priv_data, "crf", std::to_string(settings.crf).c_str(), 0);
  media::check_av(avcodec_open2(m.video.get(), codec, nullptr), path, "cannot open the H.264 encoder");
  media::check_av(avcodec_parameters_from_context(m.video_stream->codecpar, m.video.get()), path, "video stream parameters");
  m.video_stream->time_base = m.video->time_base;
  m.video_stream->avg_frame_rate = m.video->framerate;

  if (settings.audio_sample_rate > 0)
    m.audio.emplace(m.muxer.get(), "aac", settings.audio_sample_rate, settings.audio_bitrate, path);

  m.sws.reset(sws_getContext(settings.width, settings.height, AV_PIX_FMT_BGR24, settings.width, settings.height,
                             AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr));
  if (!m.sws) throw Error(path + ": libswscale cannot convert BGR to YUV 4:2:0");
  m.frame = media::make_frame();
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = settings.width;
  m.frame->height = settings.height;
  media::check_av(av_frame_get_buffer(m.frame.get(), 0), path, "video frame buffer");
  m.packet = media::make_packet();

  media::check_av(avio_open(&m.muxer->pb, m.tmp.c_str(), AVIO_FLAG_WRITE), path, "cannot open for writing");
  AVDictionary* options = nullptr;
  if (settings.faststart) av_dict_set(&options, "movflags", "+faststart", 0);
  const int header = avformat_write_header(m.muxer.get(), &options);
  av_dict_free(&options);
  media::check_av(header, path, "cannot write the mp4 header");
}

Mp4Writer::~Mp4Writer() {
  if (!impl_->finished) {
    impl_->muxer.reset();
    std::error_code ec;
    std::filesystem::remove(impl_->tmp, ec);
  }
}

void Mp4Writer::add_audio(const float* samples, std::size_t count) {
  if (!impl_->audio) throw Error(impl_->path + ": audio given to an mp4 writer made without an audio track");
  // Queue only; encoding follows the video frames so the streams interleave.
  impl_->audio->queue(samples, count);
}

void Mp4Writer::add_frame(const cv::Mat& bgr) {
  Impl& m = *impl_;
  if (bgr.type() != CV_8UC3 || bgr.cols != m.settings.width || bgr.rows != m.settings.height)
    throw Error(m.path + ": video frame must be " + std::to_string(m.settings.width) + "x" +
                std::to_string(m.settings.height) + " BGR");
  media::check_av(av_frame_make_writable(m.frame.get()), m.path, "video frame not writable");
  const uint8_t* src[1] = {bgr.data};
  const int stride[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(m.sws.get(), src, stride, 0, bgr.rows, m.frame->data, m.frame->linesize);
  const std::int64_t i = m.next_pts;
  const std::int64_t pts = i * m.ticks / m.settings.fps;
  m.send(pts, (i + 1) * m.ticks / m.settings.fps - pts);
}

void Mp4Writer::add_frame(const Yuv420Image& image, double pts_seconds, double duration_seconds) {
  Impl& m = *impl_;
  if (image.width() != m.settings.width || image.height() != m.settings.height)
    throw Error(m.path + ": video frame must be " + std::to_string(m.settings.width) + "x" +
                std::to_string(m.settings.height) + ", got " + std::to_string(image.width()) + "x" +
                std::to_string(image.height()));
  media::check_av(av_frame_make_writable(m.frame.get()), m.path, "video frame not writable");
  const cv::Mat* planes[3] = {&image.y, &image.u, &image.v};
  for (int p = 0; p < 3; ++p)
    for (int r = 0; r < planes[p]->rows; ++r)
      std::memcpy(m.frame->data[p] + static_cast<std::ptrdiff_t>(r) * m.frame->linesize[p], planes[p]->ptr(r),
                  static_cast<std::size_t>(planes[p]->cols));
  const auto pts = static_cast<std::int64_t>(std::llround(pts_seconds * m.ticks));
  const auto end = static_cast<std::int64_t>(std::llround((pts_seconds + duration_seconds) * m.ticks));
  m.send(pts, end - pts);
}

void Mp4Writer::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  media::check_av(avcodec_send_frame(m.video.get(), nullptr), m.path, "flushing the video encoder failed");
  m.write_packets();
  if (m.audio) m.audio->finish();
  media::check_av(av_write_trailer(m.muxer.get()), m.path, "cannot write the mp4 trailer");
  m.muxer.reset();
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) throw Error(m.path + ": cannot rename the finished file into place: " + ec.message());
  m.finished = true;
}

std::size_t Mp4Writer::frames_written() const { return static_cast<std::size_t>(impl_->next_pts); }

double Mp4Writer::video_seconds() const { return static_cast<double>(impl_->end_ticks) / impl_->ticks; }

}  // namespace zsm
