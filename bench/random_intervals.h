#pragma once
// Random features of the right shapes for a config, for the model benchmarks (a step's speed does
// not depend on the values). Speakers s0..s3 in turn.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"

namespace zsm::bench {

inline std::vector<IntervalFeatures> random_intervals(const ModelConfig& c, int count, std::size_t frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  std::vector<IntervalFeatures> out;
  for (int i = 0; i < count; ++i) {
    IntervalFeatures f;
    f.speaker = std::string("s").append(std::to_string(i % 4));  // append: GCC 12 -Wrestrict false positive on "lit" + string
    f.interval_id = std::to_string(i);
    f.text = Array2D<float>(frames, static_cast<std::size_t>(c.text_dim));
    f.mel = Array2D<float>(frames, static_cast<std::size_t>(c.mel_window_frames * c.mel_bins));
    f.pose = Array2D<float>(frames, static_cast<std::size_t>(c.pose_dim()));
    for (auto* a : {&f.text, &f.mel, &f.pose})
      for (auto& v : a->values) v = n(rng);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace zsm::bench
