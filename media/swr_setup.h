#pragma once
// libswresample set-up shared by the audio decoder and resample_audio: float planar output at a
// requested rate, with the highest-quality resampler this build has (SoX's when linked, librosa's
// default soxr_hq being the reference), falling back to swr's own windowed-sinc.
#include "media/libav_raii.h"

namespace zsm::media {

// in_layout / in_format / in_rate describe the input; output keeps the channel layout and is
// AV_SAMPLE_FMT_FLTP at out_rate. Throws std::runtime_error when libswresample refuses.
SwrContextPtr make_float_resampler(const AVChannelLayout& in_layout, AVSampleFormat in_format, int in_rate,
                                   int out_rate);

}  // namespace zsm::media
