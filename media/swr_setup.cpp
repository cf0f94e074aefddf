#include "media/swr_setup.h"

#include <stdexcept>
#include <string>

extern "C" {
#include <libavutil/opt.h>
}

namespace zsm::media {
namespace {

SwrContextPtr try_make(const AVChannelLayout& in_layout, AVSampleFormat in_format, int in_rate, int out_rate,
                       bool soxr) {
  SwrContext* raw = nullptr;
  AVChannelLayout layout{};  // FFmpeg 5.1 takes non-const layouts
  av_channel_layout_copy(&layout, &in_layout);
  int ret = swr_alloc_set_opts2(&raw, &layout, AV_SAMPLE_FMT_FLTP, out_rate, &layout, in_format, in_rate, 0,
                                nullptr);
  av_channel_layout_uninit(&layout);
  if (ret < 0) throw std::runtime_error("swr_alloc_set_opts2: " + av_error_text(ret));
  SwrContextPtr swr(raw);
  if (in_rate != out_rate) {
    if (soxr) {
      if (av_opt_set_int(swr.get(), "resampler", SWR_ENGINE_SOXR, 0) < 0) return nullptr;
      av_opt_set_double(swr.get(), "precision", 28.0, 0);  // soxr "very high quality"
    } else {
      av_opt_set_int(swr.get(), "filter_size", 64, 0);
      av_opt_set_int(swr.get(), "phase_shift", 12, 0);
      av_opt_set_double(swr.get(), "cutoff", 0.97, 0);
    }
  }
  ret = swr_init(swr.get());
  if (ret < 0) {
    if (soxr) return nullptr;
    throw std::runtime_error("swr_init: " + av_error_text(ret));
  }
  return swr;
}

}  // namespace

SwrContextPtr make_float_resampler(const AVChannelLayout& in_layout, AVSampleFormat in_format, int in_rate,
                                   int out_rate) {
  if (in_rate != out_rate) {
    if (auto swr = try_make(in_layout, in_format, in_rate, out_rate, true)) return swr;
  }
  return try_make(in_layout, in_format, in_rate, out_rate, false);
}

}  // namespace zsm::media
