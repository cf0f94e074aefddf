#include "eval/content_features.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace zsm {
namespace {

void centre_and_scale(std::vector<double>& v, std::size_t begin) {
  const std::size_t n = v.size() - begin;
  if (n == 0) return;
  double mean = 0;
  for (std::size_t i = begin; i < v.size(); ++i) mean += v[i];
  mean /= static_cast<double>(n);
  double norm = 0;
  for (std::size_t i = begin; i < v.size(); ++i) {
    v[i] -= mean;
    norm += v[i] * v[i];
  }
  norm = std::sqrt(norm);
  if (norm > 0)
    for (std::size_t i = begin; i < v.size(); ++i) v[i] /= norm;
}

std::size_t frame_count(const Array2D<float>& text, const Array2D<float>& mel) {
  if (!text.empty() && !mel.empty() && text.rows != mel.rows)
    throw Error("content features: text has " + std::to_string(text.rows) + " frames and mel " +
                std::to_string(mel.rows));
  return text.empty() ? mel.rows : text.rows;
}

}  // namespace

std::vector<double> content_features(const Array2D<float>& text, const Array2D<float>& mel, std::size_t mel_bins,
                                     std::size_t first, std::size_t count) {
  const std::size_t T = frame_count(text, mel);
  if (!mel.empty() && (mel_bins == 0 || mel.cols % mel_bins != 0))
    throw Error("content features: mel has " + std::to_string(mel.cols) + " columns, not a multiple of " +
                std::to_string(mel_bins) + " bins");
  const std::size_t begin = std::min(first, T), end = std::min(T, first + count);
  const double frames = static_cast<double>(end - begin);
  std::vector<double> out;
  if (!text.empty()) {
    out.assign(text.cols, 0.0);
    for (std::size_t t = begin; t < end; ++t)
      for (std::size_t c = 0; c < text.cols; ++c) out[c] += text.at(t, c);
    if (frames > 0)
      for (double& x : out) x /= frames;
    centre_and_scale(out, 0);
  }
  if (!mel.empty()) {
    const std::size_t start = out.size();
    out.resize(start + mel_bins, 0.0);
    const std::size_t windows = mel.cols / mel_bins;
    for (std::size_t t = begin; t < end; ++t)
      for (std::size_t c = 0; c < mel.cols; ++c) out[start + c % mel_bins] += mel.at(t, c);
    if (frames > 0)
      for (std::size_t b = 0; b < mel_bins; ++b) out[start + b] /= frames * static_cast<double>(windows);
    centre_and_scale(out, start);
  }
  return out;
}

std::vector<std::vector<double>> content_feature_windows(const Array2D<float>& text, const Array2D<float>& mel,
                                                         std::size_t mel_bins, std::size_t window_frames) {
  if (window_frames == 0) throw Error("content features: a window of 0 frames");
  const std::size_t T = frame_count(text, mel);
  std::vector<std::vector<double>> out;
  for (std::size_t first = 0; first < T; first += window_frames)
    out.push_back(content_features(text, mel, mel_bins, first, window_frames));
  return out;
}

}  // namespace zsm
