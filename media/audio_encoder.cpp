#include "media/audio_encoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>

#include "core/error.h"
#include "media/libav_raii.h"

extern "C" {
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
}

namespace zsm {
namespace media {
namespace {

AVSampleFormat pick_sample_format(const AVCodec* codec) {
  if (!codec->sample_fmts) return AV_SAMPLE_FMT_FLTP;
  for (const AVSampleFormat* f = codec->sample_fmts; *f != AV_SAMPLE_FMT_NONE; ++f)
    if (*f == AV_SAMPLE_FMT_FLTP || *f == AV_SAMPLE_FMT_FLT) return *f;
  return codec->sample_fmts[0];
}

}  // namespace

struct AudioStreamEncoder::Impl {
  AVFormatContext* muxer = nullptr;
  AVStream* stream = nullptr;
  CodecContextPtr codec;
  FramePtr frame;
  PacketPtr packet;
  std::string path;
  std::deque<float> queue;
  std::int64_t next_pts = 0;
  int frame_size = 1024;

  void write_packets() {
    while (true) {
      const int ret = avcodec_receive_packet(codec.get(), packet.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      check_av(ret, path, "audio encoding failed");
      av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check_av(av_interleaved_write_frame(muxer, packet.get()), path, "writing an audio packet failed");
    }
  }

  void encode_frame(std::size_t count) {
    check_av(av_frame_make_writable(frame.get()), path, "audio frame not writable");
    frame->nb_samples = static_cast<int>(count);
    const auto fmt = static_cast<AVSampleFormat>(frame->format);
    for (std::size_t i = 0; i < count; ++i) {
      const float v = std::clamp(queue[i], -1.0f, 1.0f);
      switch (fmt) {
        case AV_SAMPLE_FMT_FLT:
        case AV_SAMPLE_FMT_FLTP: reinterpret_cast<float*>(frame->data[0])[i] = v; break;
        case AV_SAMPLE_FMT_S16:
        case AV_SAMPLE_FMT_S16P:
          reinterpret_cast<std::int16_t*>(frame->data[0])[i] = static_cast<std::int16_t>(std::lround(v * 32767.0f));
          break;
        case AV_SAMPLE_FMT_S32:
        case AV_SAMPLE_FMT_S32P:
          reinterpret_cast<std::int32_t*>(frame->data[0])[i] =
              static_cast<std::int32_t>(std::llround(static_cast<double>(v) * 2147483647.0));
          break;
        default: throw Error(path + ": audio encoder wants an unsupported sample format");
      }
    }
    queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(count));
    frame->pts = next_pts;
    next_pts += static_cast<std::int64_t>(count);
    check_av(avcodec_send_frame(codec.get(), frame.get()), path, "audio encoding failed");
    write_packets();
  }
};

AudioStreamEncoder::AudioStreamEncoder(AVFormatContext* muxer, const std::string& encoder, int sample_rate,
                                       int bitrate, const std::string& path_for_messages)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);  // no encoder statistics on stderr
  m.muxer = muxer;
  m.path = path_for_messages;
  const AVCodec* codec = avcodec_find_encoder_by_name(encoder.c_str());
  if (!codec) throw Error(m.path + ": this FFmpeg build has no " + encoder + " encoder (install libavcodec-extra)");
  m.stream = avformat_new_stream(muxer, nullptr);
  if (!m.stream) throw std::bad_alloc();
  m.codec.reset(avcodec_alloc_context3(codec));
  if (!m.codec) throw std::bad_alloc();
  m.codec->sample_fmt = pick_sample_format(codec);
  m.codec->sample_rate = sample_rate;
  av_channel_layout_default(&m.codec->ch_layout, 1);
  m.codec->bit_rate = bitrate;
  m.codec->time_base = AVRational{1, sample_rate};
  if (muxer->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  check_av(avcodec_open2(m.codec.get(), codec, nullptr), m.path, "cannot open the " + encoder + " encoder");
  check_av(avcodec_parameters_from_context(m.stream->codecpar, m.codec.get()), m.path, "audio stream parameters");
  m.stream->time_base = m.codec->time_base;
  m.frame_size = m.codec->frame_size > 0 ? m.codec->frame_size : 1024;
  m.frame = make_frame();
  m.frame->format = m.codec->sample_fmt;
  m.frame->sample_rate = sample_rate;
  check_av(av_channel_layout_copy(&m.frame->ch_layout, &m.codec->ch_layout), m.path, "audio channel layout");
  m.frame->nb_samples = m.frame_size;
  check_av(av_frame_get_buffer(m.frame.get(), 0), m.path, "audio frame buffer");
  m.packet = make_packet();
}

AudioStreamEncoder::~AudioStreamEncoder() = default;

void AudioStreamEncoder::queue(const float* samples, std::size_t count) {
  impl_->queue.insert(impl_->queue.end(), samples, samples + count);
}

void AudioStreamEncoder::push(const float* samples, std::size_t count) {
  queue(samples, count);
  const auto fs = static_cast<std::size_t>(impl_->frame_size);
  while (impl_->queue.size() >= fs) impl_->encode_frame(fs);
}

void AudioStreamEncoder::encode_until(double seconds) {
  Impl& m = *impl_;
  const auto fs = static_cast<std::size_t>(m.frame_size);
  const auto limit = static_cast<std::int64_t>(seconds * m.codec->sample_rate);
  while (m.queue.size() >= fs && m.next_pts < limit) m.encode_frame(fs);
}

void AudioStreamEncoder::finish() {
  Impl& m = *impl_;
  const auto fs = static_cast<std::size_t>(m.frame_size);
  while (m.queue.size() >= fs) m.encode_frame(fs);
  if (!m.queue.empty()) {
    // The last frame: fixed-frame-size codecs need a full one, padded with silence, unless they
    // take a short last frame (FFmpeg's AAC), which keeps the stream's duration exact. Not
    // libmp3lame: FFmpeg 5.1's wrapper advertises it but then warns "Trying to remove 576 samples,
    // but the queue is empty" for every file; MP3 pads its last frame in any case.
    const bool small_last = (m.codec->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME) &&
                            m.codec->codec_id != AV_CODEC_ID_MP3;
    const bool variable = (m.codec->codec->capabilities & AV_CODEC_CAP_VARIABLE_FRAME_SIZE) || small_last;
    const std::size_t n = m.queue.size();
    if (!variable) m.queue.resize(fs, 0.0f);
    m.encode_frame(variable ? n : fs);
  }
  check_av(avcodec_send_frame(m.codec.get(), nullptr), m.path, "flushing the audio encoder failed");
  m.write_packets();
}

double AudioStreamEncoder::seconds_encoded() const {
  return static_cast<double>(impl_->next_pts) / impl_->codec->sample_rate;
}

}  // namespace media

void write_audio_file(const std::string& path, const std::vector<float>& samples, int sample_rate, int bitrate) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string format, encoder;
  if (ext == ".mp3") format = "mp3", encoder = "libmp3lame";
  else if (ext == ".m4a") format = "ipod", encoder = "aac";
  else if (ext == ".wav") format = "wav", encoder = "pcm_s16le";
  else throw Error(path + ": unknown audio file type '" + ext + "': use .mp3, .m4a or .wav");
  const std::string tmp = path + ".tmp";
  {
    AVFormatContext* raw = nullptr;
    media::check_av(avformat_alloc_output_context2(&raw, nullptr, format.c_str(), tmp.c_str()), path, "cannot create the muxer");
    media::OutputFormatContextPtr muxer(raw);
    media::AudioStreamEncoder audio(muxer.get(), encoder, sample_rate, bitrate, path);
    // Reproducible output: no encoder version or creation time in the file.
    muxer->flags |= AVFMT_FLAG_BITEXACT;
    media::check_av(avio_open(&muxer->pb, tmp.c_str(), AVIO_FLAG_WRITE), path, "cannot open for writing");
    media::check_av(avformat_write_header(muxer.get(), nullptr), path, "cannot write the header");
    audio.push(samples.data(), samples.size());
    audio.finish();
    media::check_av(av_write_trailer(muxer.get()), path, "cannot write the trailer");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot rename the finished file into place: " + ec.message());
}

}  // namespace zsm
