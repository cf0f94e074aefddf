#include "model/interval_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "model/zsmstm_runner.h"

namespace zsm {

namespace {

// Raised-cosine rise over `length` frames, sampled at frame centres: r(u) + r(length - 1 - u) = 1.
double rise(std::size_t u, std::size_t length) {
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (static_cast<double>(u) + 0.5) / static_cast<double>(length));
}

}  // namespace

void SynthesisWindowing::validate() const {
  if (crossfade < 1 || warmup + 2 * crossfade > segment)
    throw Error("synthesis windowing: segment " + std::to_string(segment) + ", warm-up " + std::to_string(warmup) +
                ", cross-fade " + std::to_string(crossfade) + " do not fit (need 1 <= cross-fade and warm-up + 2 x cross-fade <= segment)");
}

SynthesisWindowing default_windowing(std::size_t segment) {
  SynthesisWindowing w;
  w.segment = segment;
  w.warmup = segment / 4;
  w.crossfade = std::max<std::size_t>(1, segment / 4);
  w.validate();
  return w;
}

std::vector<std::size_t> synthesis_window_starts(std::size_t frames, const SynthesisWindowing& w) {
  w.validate();
  if (frames == 0) return {};
  if (frames <= w.segment) return {0};
  std::vector<std::size_t> starts;
  for (std::size_t s = 0; s + w.segment < frames; s += w.hop()) starts.push_back(s);
  if (starts.back() + w.segment < frames) starts.push_back(frames - w.segment);
  return starts;
}

double synthesis_window_weight(std::size_t i, std::size_t k, std::size_t n, const SynthesisWindowing& w) {
  if (k > 0) {
    if (i < w.warmup) return 0.0;
    if (i < w.warmup + w.crossfade) return rise(i - w.warmup, w.crossfade);
  }
  if (k + 1 < n && i >= w.segment - w.crossfade) return 1.0 - rise(i - (w.segment - w.crossfade), w.crossfade);
  return 1.0;
}

Array2D<float> blend_synthesis_windows(const std::vector<Array2D<float>>& windows, const std::vector<std::size_t>& starts,
                                       std::size_t frames, const SynthesisWindowing& w) {
  if (windows.size() != starts.size() || windows.empty())
    throw Error("blend_synthesis_windows: " + std::to_string(windows.size()) + " windows for " + std::to_string(starts.size()) + " starts");
  const std::size_t cols = windows.front().cols;
  std::vector<double> sum(frames * cols, 0.0), weight(frames, 0.0);
  for (std::size_t k = 0; k < windows.size(); ++k) {
    if (windows[k].rows != w.segment || windows[k].cols != cols)
      throw Error("blend_synthesis_windows: window " + std::to_string(k) + " is (" + std::to_string(windows[k].rows) + ", " +
                  std::to_string(windows[k].cols) + "), expected (" + std::to_string(w.segment) + ", " + std::to_string(cols) + ")");
    for (std::size_t i = 0; i < w.segment && starts[k] + i < frames; ++i) {
      const double a = synthesis_window_weight(i, k, windows.size(), w);
      if (a <= 0) continue;
      const std::size_t t = starts[k] + i;
      weight[t] += a;
      for (std::size_t c = 0; c < cols; ++c) sum[t * cols + c] += a * windows[k].at(i, c);
    }
  }
  Array2D<float> out(frames, cols);
  for (std::size_t t = 0; t < frames; ++t) {
    if (weight[t] <= 0) throw Error("blend_synthesis_windows: frame " + std::to_string(t) + " is covered by no window");
    for (std::size_t c = 0; c < cols; ++c) out.at(t, c) = static_cast<float>(sum[t * cols + c] / weight[t]);
  }
  return out;
}

IntervalFeatures synthesis_window_input(const IntervalFeatures& content, std::size_t first, std::size_t segment,
                                        std::size_t pose_dim) {
  const std::size_t frames = std::min(content.text.rows, content.mel.rows);
  if (frames == 0) throw Error("synthesis: " + content.path + " has no content frames");
  IntervalFeatures out;
  out.interval_id = content.interval_id;
  out.speaker = content.speaker;
  out.split = content.split;
  out.path = content.path;
  out.text = Array2D<float>(segment, content.text.cols);
  out.mel = Array2D<float>(segment, content.mel.cols);
  out.pose = Array2D<float>(segment, pose_dim);
  for (std::size_t i = 0; i < segment; ++i) {
    const std::size_t t = std::min(first + i, frames - 1);  // past the end: the last frame held
    std::copy(content.text.row(t), content.text.row(t) + content.text.cols, out.text.row(i));
    std::copy(content.mel.row(t), content.mel.row(t) + content.mel.cols, out.mel.row(i));
  }
  return out;
}

std::vector<Array2D<float>> synthesize_intervals(const ZsmstmRunner& runner, const std::vector<SynthesisRequest>& requests,
                                                 std::size_t max_batch) {
  return synthesize_intervals(runner, requests, default_windowing(static_cast<std::size_t>(runner.info().config.segment_frames)),
                              max_batch);
}

std::vector<Array2D<float>> synthesize_intervals(const ZsmstmRunner& runner, const std::vector<SynthesisRequest>& requests,
                                                 const SynthesisWindowing& windowing, std::size_t max_batch) {
  const auto& config = runner.info().config;
  if (windowing.segment != static_cast<std::size_t>(config.segment_frames))
    throw Error("synthesis windowing has segment " + std::to_string(windowing.segment) + ", the model's is " +
                std::to_string(config.segment_frames));
  windowing.validate();
  max_batch = std::max<std::size_t>(1, max_batch);
  const std::size_t pose_dim = static_cast<std::size_t>(config.pose_dim());

  // Every window of every request, in order; generated in batches of max_batch.
  struct Window {
    std::size_t request, first;
  };
  std::vector<std::vector<std::size_t>> starts(requests.size());
  std::vector<std::size_t> frames(requests.size());
  std::vector<Window> windows;
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const auto& q = requests[r];
    if (!q.content || !q.style) throw Error("synthesize_intervals: request " + std::to_string(r) + " has no content or style");
    if (q.style->size() != runner.style_dim())
      throw Error("style vector has " + std::to_string(q.style->size()) + " values, this checkpoint's style has " +
                  std::to_string(runner.style_dim()));
    frames[r] = std::min(q.content->text.rows, q.content->mel.rows);
    if (frames[r] == 0) throw Error("synthesis: " + q.content->path + " has no content frames");
    starts[r] = synthesis_window_starts(frames[r], windowing);
    for (std::size_t s : starts[r]) windows.push_back({r, s});
  }
  std::vector<std::vector<Array2D<float>>> generated(requests.size());
  for (std::size_t b = 0; b < windows.size(); b += max_batch) {
    const std::size_t end = std::min(windows.size(), b + max_batch);
    std::vector<IntervalFeatures> inputs;
    std::vector<std::vector<float>> styles;
    inputs.reserve(end - b);
    styles.reserve(end - b);
    for (std::size_t i = b; i < end; ++i) {
      inputs.push_back(synthesis_window_input(*requests[windows[i].request].content, windows[i].first, windowing.segment, pose_dim));
      styles.push_back(*requests[windows[i].request].style);
    }
    auto poses = runner.generate_batch(inputs, styles);
    for (std::size_t i = b; i < end; ++i) generated[windows[i].request].push_back(std::move(poses[i - b]));
  }
  std::vector<Array2D<float>> out;
  out.reserve(requests.size());
  for (std::size_t r = 0; r < requests.size(); ++r)
    out.push_back(blend_synthesis_windows(generated[r], starts[r], frames[r], windowing));
  return out;
}

Array2D<float> synthesize_interval(const ZsmstmRunner& runner, const IntervalFeatures& content, const std::vector<float>& style,
                                   std::size_t max_batch) {
  return synthesize_intervals(runner, {SynthesisRequest{&content, &style}}, max_batch).front();
}

}  // namespace zsm
