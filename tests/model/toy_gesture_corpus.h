#pragma once
// A tiny gesture corpus with known styles, built in memory for the model tests. Content: word
// onsets at content-seeded times, each with a word class that shows in the text rows and the mel
// rows. Pose: each onset starts a 12-frame stroke whose shape depends on the word class, scaled by
// the speaker's amplitude, made of the speaker's number of beats (so speed ~ amplitude x beats).
// The same content can be rendered in any speaker's style (counterfactual ground truth).
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"

namespace zsm::testing {

struct ToyStyle {
  std::string speaker;
  float amplitude;
  int beats;  // half-oscillations per stroke
};

inline ModelConfig toy_config() {
  ModelConfig c = ModelConfig::cpu();
  c.name = "toy";
  c.segment_frames = 32;  // half the PATS window: twice the steps per second, strokes still fit
  c.text_dim = 16;
  c.mel_bins = 8;
  c.mel_window_frames = 2;
  c.joints = {3, 6, 2};  // wrists and an elbow: 6 pose values
  c.speech_dim = 32;
  c.speech_layers = 1;
  c.speech_heads = 2;
  c.speech_ff_dim = 64;
  c.speech_freq_patch = 8;
  c.text_proj_dim = 16;
  c.content_heads = 4;
  c.style_lstm_layers = 1;
  c.style_lstm_hidden = 32;
  c.style_heads = 4;
  c.d_model = 48;
  c.decoder_heads = 2;
  c.decoder_ff_dim = 96;
  c.dis_hidden = 32;
  c.batch_size = 32;
  c.train_hop = 8;
  c.lr = 3e-3;
  c.warmup_steps = 40;
  c.dis_lr = 1e-3;
  c.lambda_max = 0.05;
  return c;
}

struct ToyContent {
  std::vector<int> onsets, classes;
};

inline ToyContent toy_content(std::size_t frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> gap(10, 22), cls(0, 3);
  ToyContent c;
  for (int t = gap(rng) / 2; t < static_cast<int>(frames); t += gap(rng)) {
    c.onsets.push_back(t);
    c.classes.push_back(cls(rng));
  }
  return c;
}

// Pose (frames, 6) of `content` performed in `style`.
inline Array2D<float> toy_pose(const ToyContent& content, std::size_t frames, const ToyStyle& style) {
  static const float shapes[4][6] = {{1, 0.2f, 0.5f, -1, 0.3f, -0.4f},
                                     {-0.5f, 1, 0.2f, 0.6f, -1, 0.3f},
                                     {0.8f, 0.8f, -0.6f, 0.8f, 0.8f, 0.6f},
                                     {-1, -0.4f, 0.9f, 0.2f, 0.5f, -1}};
  const float rest[6] = {-60, 60, -40, 120, 110, 60};
  Array2D<float> pose(frames, 6);
  for (std::size_t t = 0; t < frames; ++t)
    for (int d = 0; d < 6; ++d) pose.at(t, static_cast<std::size_t>(d)) = rest[d];
  for (std::size_t i = 0; i < content.onsets.size(); ++i) {
    constexpr int kStrokeFrames = 12;
    for (int u = 0; u < kStrokeFrames; ++u) {
      const std::size_t t = static_cast<std::size_t>(content.onsets[i] + u);
      if (t >= frames) break;
      const float bump = std::sin(3.14159265f * static_cast<float>(style.beats * u) / static_cast<float>(kStrokeFrames));
      for (int d = 0; d < 6; ++d)
        pose.at(t, static_cast<std::size_t>(d)) += 40.f * style.amplitude * shapes[content.classes[i]][d] * bump;
    }
  }
  return pose;
}

// `speaker_cue` > 0 gives the speech and text a voice of the speaker's style (a steady offset of
// two mel bins and one text dimension by amplitude and beats), as real speech carries the speaker:
// then h_content CAN hold the style, and only the fader keeps it out.
inline IntervalFeatures toy_interval(const ToyStyle& style, std::size_t frames, std::uint32_t content_seed,
                                     const std::string& split, float speaker_cue = 0.f) {
  const ToyContent content = toy_content(frames, content_seed);
  IntervalFeatures f;
  f.interval_id = style.speaker + "_" + std::to_string(content_seed);
  f.speaker = style.speaker;
  f.split = split;
  f.path = "toy/" + f.interval_id;
  std::mt19937 rng(content_seed * 7919u + 1);
  std::normal_distribution<float> noise(0.f, 0.05f);
  f.text = Array2D<float>(frames, 16);
  f.mel = Array2D<float>(frames, 2 * 8);
  for (auto& v : f.text.values) v = noise(rng);
  for (auto& v : f.mel.values) v = -4.f + noise(rng);
  for (std::size_t i = 0; i < content.onsets.size(); ++i) {
    const int k = content.classes[i];
    for (int u = 0; u < 4; ++u) {
      const std::size_t t = static_cast<std::size_t>(content.onsets[i] + u);
      if (t >= frames) break;
      f.text.at(t, static_cast<std::size_t>(k)) += 1.f;
      f.text.at(t, 4) += u == 0 ? 1.f : 0.f;  // onset marker
      for (std::size_t m = 0; m < 16; ++m)
        f.mel.at(t, m) += (u < 2 ? 3.f : 1.f) * (static_cast<int>(m % 8) == 2 * k ? 1.5f : 0.5f);
    }
  }
  if (speaker_cue > 0)
    for (std::size_t t = 0; t < frames; ++t) {
      for (std::size_t m = 0; m < 16; m += 8) {
        f.mel.at(t, m + 7) += speaker_cue * (style.amplitude - 1.1f);
        f.mel.at(t, m + 5) += speaker_cue * (static_cast<float>(style.beats) - 1.5f);
      }
      f.text.at(t, 15) += speaker_cue * (style.amplitude - 1.1f);
    }
  f.pose = toy_pose(content, frames, style);
  return f;
}

inline std::vector<ToyStyle> toy_styles() {
  return {{"small_slow", 0.6f, 1}, {"small_fast", 0.6f, 2}, {"large_slow", 1.6f, 1}, {"large_fast", 1.6f, 2}};
}

}  // namespace zsm::testing
