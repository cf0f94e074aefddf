#pragma once
// Inference with a trained checkpoint (torch-free facade; later commands build on it: style bank,
// synthesis, evaluation). Inputs are raw (un-normalised) IntervalFeatures of exactly
// config.segment_frames frames, e.g. slice_frames(load_interval_features(path, config), first, 64);
// the runner normalises them with the checkpoint's statistics.
#include <memory>
#include <string>
#include <vector>

#include "model/checkpoint_info.h"
#include "model/interval_features.h"
#include "core/array2d.h"

namespace zsm {

class ZsmstmRunner {
 public:
  // InputError when the file is not a valid checkpoint or its weights do not fit its config.
  explicit ZsmstmRunner(const std::string& checkpoint, const std::string& device = "cpu");
  ~ZsmstmRunner();
  ZsmstmRunner(ZsmstmRunner&&) noexcept;
  ZsmstmRunner& operator=(ZsmstmRunner&&) noexcept;

  const CheckpointInfo& info() const;
  std::size_t style_dim() const;

  // h_style of one segment, and a speaker's style: the mean over segment styles.
  std::vector<float> segment_style(const IntervalFeatures& segment) const;
  std::vector<float> style_embedding(const std::vector<IntervalFeatures>& segments) const;
  // h_style of several segments in one batched forward pass (same values as segment_style, to
  // float tolerance), one vector per segment, in order.
  std::vector<std::vector<float>> segment_styles(const std::vector<IntervalFeatures>& segments) const;
  // Poses (segment_frames, 2J) in pose/normalize units (x of each joint, then y) from the content
  // (text, mel) of `content` and a style vector; content.pose is not read.
  Array2D<float> generate(const IntervalFeatures& content, const std::vector<float>& style) const;
  // The same for several (content, style) pairs in one batched pass, one result per pair, in order.
  std::vector<Array2D<float>> generate_batch(const std::vector<IntervalFeatures>& contents,
                                             const std::vector<std::vector<float>>& styles) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
