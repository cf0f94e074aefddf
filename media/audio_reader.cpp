#include "media/audio_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/error.h"
#include "core/fixed_decimals.h"
#include "media/libav_raii.h"
#include "media/stream_decoder.h"
#include "media/swr_setup.h"

namespace zsm {
namespace {

// Appends the mono mean of `planes` (nb_channels float planes of n samples) to out: librosa's
// to_mono (the channel mean), not swr's default downmix (which sums at -3 dB).
void append_mono(uint8_t* const* planes, int channels, int n, std::vector<float>& out) {
  if (n <= 0) return;
  const std::size_t base = out.size();
  out.resize(base + static_cast<std::size_t>(n), 0.0f);
  float* dst = out.data() + base;
  for (int c = 0; c < channels; ++c) {
    const auto* src = reinterpret_cast<const float*>(planes[c]);
    for (int i = 0; i < n; ++i) dst[i] += src[i];
  }
  if (channels > 1) {
    const float scale = 1.0f / static_cast<float>(channels);
    for (int i = 0; i < n; ++i) dst[i] *= scale;
  }
}

}  // namespace

struct AudioReader::Impl {
  Impl(const std::string& p, bool watch_video)
      : decoder(p, AVMEDIA_TYPE_AUDIO, {.threads = 1, .watch = watch_video ? AVMEDIA_TYPE_VIDEO : AVMEDIA_TYPE_UNKNOWN}),
        frame(media::make_frame()) {}
  ~Impl() { av_channel_layout_uninit(&layout); }

  media::StreamDecoder decoder;
  media::FramePtr frame;
  media::SwrContextPtr swr;
  AVChannelLayout layout{};
  int in_rate = 0;
  AVSampleFormat in_format = AV_SAMPLE_FMT_NONE;
  int channels = 0;
  int target_rate = 0;
  int out_rate = 0;
  double start = 0;
  double input_seconds = 0;  // decoded (and filled) since `start`
  bool have_start = false;
  bool timed_start = false;  // the first frame had a timestamp: later ones can be checked against it
  bool decoder_done = false;
  bool flushed = false;
  std::vector<uint8_t*> planes;
  std::vector<std::vector<float>> plane_storage;
  std::vector<float> pending;  // samples converted while peeking at the first frame
  std::size_t samples_given = 0;  // by read(), so far

  const std::string& path() const { return decoder.path(); }

  // The next samples, before read()'s check.
  bool read_block(std::vector<float>& out) {
    if (!pending.empty()) {
      out.insert(out.end(), pending.begin(), pending.end());
      pending.clear();
      return true;
    }
    const std::size_t before = out.size();
    while (!decoder_done) {
      if (!decode_one(out)) {
        decoder_done = true;
        break;
      }
      if (out.size() > before) return true;
    }
    if (!flushed && swr) {
      flushed = true;
      while (convert(nullptr, 0, out) > 0) {
      }
    }
    return out.size() > before;
  }

  int convert(const uint8_t** in, int in_samples, std::vector<float>& out) {
    const int capacity = swr_get_out_samples(swr.get(), in_samples);
    if (capacity <= 0) return 0;
    for (auto& p : plane_storage) p.resize(static_cast<std::size_t>(capacity));
    for (int c = 0; c < channels; ++c)
      planes[static_cast<std::size_t>(c)] = reinterpret_cast<uint8_t*>(plane_storage[static_cast<std::size_t>(c)].data());
    const int got = swr_convert(swr.get(), planes.data(), capacity, in, in_samples);
    if (got < 0) throw InputError(path(), "cannot be resampled (" + media::av_error_text(got) + ")");
    append_mono(planes.data(), channels, got, out);
    return got;
  }

  // Silence for the time between the samples so far and a frame that starts later (a dropout in a
  // recording, packets a damaged stretch lost), so that what follows keeps its time. Timestamp
  // jitter is none: only a gap of more than 1.5 frames and 0.1 s counts (less moves the speech by
  // under 1.5 pose frames); a jump over 10 s is a timestamp reset, not a gap. The silence goes in
  // at the input rate, so the resampler keeps the samples in order.
  void fill_gap_before(double frame_start, int frame_samples) {
    const double gap = frame_start - (start + input_seconds);
    const double tolerance = std::max(0.1, 1.5 * frame_samples / in_rate);
    if (!(gap > tolerance) || gap > 10.0) return;
    const int silent = static_cast<int>(std::lround(gap * in_rate));
    if (swr_inject_silence(swr.get(), silent) < 0) return;
    input_seconds += static_cast<double>(silent) / in_rate;  // it comes out with the next samples converted
  }

  // Decodes one frame with samples and converts it into `out`; false at the decoder's end.
  bool decode_one(std::vector<float>& out) {
    AVCodecContext* codec = decoder.codec();
    while (decoder.next(frame.get())) {
      if (frame->nb_samples <= 0) continue;
      AVChannelLayout frame_layout{};
      if (frame->ch_layout.nb_channels > 0 && frame->ch_layout.order != AV_CHANNEL_ORDER_UNSPEC)
        av_channel_layout_copy(&frame_layout, &frame->ch_layout);
      else
        av_channel_layout_default(&frame_layout, std::max(1, frame->ch_layout.nb_channels > 0
                                                                 ? frame->ch_layout.nb_channels
                                                                 : codec->ch_layout.nb_channels));
      const auto format = static_cast<AVSampleFormat>(frame->format);
      if (!swr || frame->sample_rate != in_rate || format != in_format ||
          av_channel_layout_compare(&frame_layout, &layout) != 0) {
        if (swr) convert(nullptr, 0, out);  // flush what the old converter holds
        av_channel_layout_uninit(&layout);
        av_channel_layout_copy(&layout, &frame_layout);
        in_rate = frame->sample_rate;
        in_format = format;
        if (out_rate == 0) out_rate = target_rate > 0 ? target_rate : in_rate;
        channels = layout.nb_channels;
        planes.assign(static_cast<std::size_t>(channels), nullptr);
        plane_storage.assign(static_cast<std::size_t>(channels), {});
        try {
          swr = media::make_float_resampler(layout, in_format, in_rate, out_rate);
        } catch (const std::runtime_error& e) {
          av_channel_layout_uninit(&frame_layout);
          throw InputError(path(), std::string("has audio libswresample cannot convert (") + e.what() + ")");
        }
      }
      av_channel_layout_uninit(&frame_layout);
      const double t = decoder.frame_seconds(frame.get());
      if (!have_start) {
        start = std::isnan(t) ? 0.0 : t;
        timed_start = !std::isnan(t);
        have_start = true;
      } else if (timed_start && !std::isnan(t)) {
        fill_gap_before(t, frame->nb_samples);
      }
      convert(const_cast<const uint8_t**>(frame->extended_data), frame->nb_samples, out);
      input_seconds += static_cast<double>(frame->nb_samples) / in_rate;
      return true;
    }
    return false;
  }
};

AudioReader::AudioReader(const std::string& path, int target_rate, bool watch_video)
    : impl_(std::make_unique<Impl>(path, watch_video)) {
  impl_->target_rate = target_rate;
  if (!impl_->decode_one(impl_->pending))
    throw InputError(path, "has an audio stream with no decodable samples (truncated or damaged?)");
}

AudioReader::~AudioReader() = default;

bool AudioReader::read(std::vector<float>& out) {
  Impl& m = *impl_;
  const std::size_t before = out.size();
  const bool more = m.read_block(out);
  // A float WAV can hold NaN or infinity; every feature computed over it would be NaN.
  const auto bad = std::find_if(out.begin() + static_cast<std::ptrdiff_t>(before), out.end(), [](float v) { return !std::isfinite(v); });
  if (bad != out.end()) {
    const auto at = m.samples_given + static_cast<std::size_t>(bad - out.begin()) - before;
    throw InputError(m.path(), "has a sample that is not a number (NaN or infinity) at " +
                                   fixed_decimals(m.start + static_cast<double>(at) / m.out_rate, 3) + " s");
  }
  m.samples_given += out.size() - before;
  return more;
}

int AudioReader::sample_rate() const { return impl_->out_rate; }
int AudioReader::native_sample_rate() const { return impl_->in_rate; }
double AudioReader::start_seconds() const { return impl_->start; }
const std::string& AudioReader::path() const { return impl_->path(); }

AudioReader::VideoPackets AudioReader::video_packets() const {
  const media::StreamDecoder& d = impl_->decoder;
  const media::WatchedStream& w = d.watched();
  VideoPackets v;
  if (w.stream == nullptr) return v;
  v.has_stream = true;
  v.all_timed = w.all_timed;
  if (w.first_pts != AV_NOPTS_VALUE) v.first_seconds = d.seconds_of(w.stream, w.first_pts);
  v.duration_seconds = media::stream_duration_seconds(d.format(), w.stream);
  if (w.first_pts != AV_NOPTS_VALUE && w.end_pts != AV_NOPTS_VALUE)  // the frames' own span, when longer
    v.duration_seconds = std::max(v.duration_seconds, d.seconds_of(w.stream, w.end_pts) - d.seconds_of(w.stream, w.first_pts));
  return v;
}

}  // namespace zsm
