#include "media/video_encoder.h"

#include <filesystem>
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
  std::int64_t next_pts = 0;
  bool finished = false;

  void write_packets() {
    while (true) {
      const int ret = avcodec_receive_packet(video.get(), packet.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      media::check_av(ret, path, "video encoding failed");
      if (packet->duration <= 0) packet->duration = 1;  // one frame, so the last frame has a length too
      av_packet_rescale_ts(packet.get(), video->time_base, video_stream->time_base);
      packet->stream_index = video_stream->index;
      media::check_av(av_interleaved_write_frame(muxer.get(), packet.get()), path, "writing a video packet failed");
    }
  }
};

Mp4Writer::Mp4Writer(const std::string& path, const Mp4Settings& settings) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // x264 and the AAC encoder report statistics at info level: keep stderr to warnings and errors.
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  m.path = path;
  m.tmp = path + ".tmp";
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
  m.video->time_base = AVRational{1, settings.fps};
  m.video->framerate = AVRational{settings.fps, 1};
  m.video->gop_size = 2 * settings.fps;
  m.video->thread_count = 1;  // intervals are encoded in parallel; one thread each keeps output reproducible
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
  media::check_av(avformat_write_header(m.muxer.get(), nullptr), path, "cannot write the mp4 header");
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
  m.frame->pts = m.next_pts++;
  media::check_av(avcodec_send_frame(m.video.get(), m.frame.get()), m.path, "video encoding failed");
  m.write_packets();
  if (m.audio) m.audio->encode_until(static_cast<double>(m.next_pts) / m.settings.fps);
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

}  // namespace zsm
