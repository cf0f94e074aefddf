#include "synth/gesture_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pose/pose_normalization.h"
#include "core/pats_interval.h"
#include "synth/content_random.h"
#include "synth/figure_kinematics.h"

namespace zsm::synth {
namespace {

constexpr double kFps = 15.0;
constexpr double kPi = std::numbers::pi;

// One stroke of one or both hands: a displacement of the wrist from rest, and a hand shape,
// weighted by an envelope rise -> hold -> fall.
struct Stroke {
  double onset = 0, apex = 0, hold_end = 0, end = 0;
  bool hand[2] = {false, false};
  BodyPoint target[2];     // absolute body-unit wrist target per hand
  HandShape shape;
  double wrist_flex = 0;

  double envelope(double t) const {
    if (t <= onset || t >= end) return 0.0;
    if (t < apex) return 0.5 - 0.5 * std::cos(kPi * (t - onset) / (apex - onset));
    if (t <= hold_end) return 1.0;
    return 0.5 + 0.5 * std::cos(kPi * (t - hold_end) / (end - hold_end));
  }
};

HandShape open_hand(double e) {
  HandShape h;
  h.extension.fill(e);
  return h;
}

// Rest posture of one arm in body units.
BodyPoint rest_point(const SpeakerStyle& s) {
  const BodyPoint low{1.2 + 0.3 * s.elbow_out, 2.05};
  const BodyPoint chest{0.45 + 0.2 * s.elbow_out, 1.3};
  const double h = std::clamp(s.rest_height, 0.0, 1.0);
  // Expansive speakers (large amplitude) also hold their arms wider at rest.
  const double spread = std::clamp(0.6 * (s.amplitude - 1.0), -0.35, 0.7);
  return {low.x + (chest.x - low.x) * h + spread, low.y + (chest.y - low.y) * h};
}

bool is_shape_class(WordClass c) {
  return c == WordClass::kUp || c == WordClass::kWide || c == WordClass::kSelf || c == WordClass::kNumber ||
         c == WordClass::kNegation;
}

std::vector<Stroke> plan_strokes(const ContentTimeline& content, const SpeakerStyle& style, BodyPoint rest) {
  std::vector<Stroke> strokes;
  const int dominant = style.dominant_hand == DominantHand::kLeft ? 1 : 0;
  for (std::size_t i = 0; i < content.words.size(); ++i) {
    const TimedWord& w = content.words[i];
    // The same draws, in the same order, whatever the style.
    ContentRandom r(derive_seed(content.content_seed, i), "word");
    const double u_gate = r.uniform(), u_hand = r.uniform(), u_size = r.uniform(), u_dx = r.uniform(),
                 u_dy = r.uniform(), u_rise = r.uniform(), u_hold = r.uniform(), u_flex = r.uniform();
    const bool shaped = is_shape_class(w.word_class);
    const double chance = shaped ? std::min(1.0, 0.55 + 0.5 * style.gesture_rate)
                                 : (w.stressed ? style.gesture_rate : 0.08 * style.gesture_rate);
    if (u_gate >= chance) continue;

    Stroke s;
    const double word_len = std::max(0.05, w.end_s - w.start_s);
    s.apex = w.start_s + std::min(0.15, 0.4 * word_len);
    s.onset = s.apex - style.stroke_duration * (0.8 + 0.4 * u_rise);
    const double hold = shaped ? std::max(0.2, w.end_s - s.apex) + 0.2 * u_hold : 0.03 + 0.12 * u_hold;
    s.hold_end = s.apex + hold;
    s.end = s.hold_end + 1.4 * style.stroke_duration + 0.08;
    const double amp = style.amplitude * (0.55 + 0.9 * w.energy) * (0.85 + 0.3 * u_size);

    bool both = style.dominant_hand == DominantHand::kBoth;
    int hand = u_hand < 0.8 ? dominant : 1 - dominant;
    BodyPoint target = rest;
    s.shape = open_hand(0.8);
    s.wrist_flex = 0.3 * (u_flex - 0.5);
    switch (w.word_class) {
      case WordClass::kUp:
        target = {0.7 + 0.3 * u_dx, -0.75};
        s.shape = open_hand(0.35);
        s.shape.extension[1] = 1.0;  // pointing up
        both = false;
        break;
      case WordClass::kWide:
        target = {2.1, 0.45 + 0.2 * u_dy};
        s.shape = open_hand(1.0);
        both = true;
        break;
      case WordClass::kSelf:
        target = {-0.05 + 0.1 * u_dx, 1.15 + 0.15 * u_dy};
        s.shape = open_hand(0.95);
        s.wrist_flex = 0.9;
        both = false;
        hand = dominant;
        break;
      case WordClass::kNumber:
        target = {0.6 + 0.1 * u_dx, 0.5};
        s.shape = open_hand(0.05);
        for (int f = 0; f < std::clamp(w.number_value, 0, 5); ++f)
          s.shape.extension[static_cast<std::size_t>(f == 4 ? 0 : f + 1)] = 1.0;  // index first, thumb last
        both = false;
        hand = dominant;
        break;
      case WordClass::kNegation:
        target = {1.9, 1.25 + 0.1 * u_dy};
        s.shape = open_hand(1.0);
        s.wrist_flex = -0.8;
        both = true;
        break;
      default:  // a beat: up and out (forward is invisible in 2D), then back
        target = {rest.x + 0.6 * amp * (0.4 + u_dx), rest.y - 0.45 * amp * (0.6 + 0.6 * u_dy)};
        break;
    }
    // Shaped gestures have their place (chest, above the shoulder, wide); how far the hand gets
    // there from rest follows the amplitude, as beats do.
    if (shaped) {
      const double reach = std::clamp(0.1 + 0.75 * amp, 0.25, 1.8);
      target = {rest.x + (target.x - rest.x) * reach, rest.y + (target.y - rest.y) * reach};
    }
    s.shape.wrist_flex = s.wrist_flex;
    for (int a = 0; a < 2; ++a) {
      s.hand[a] = both || a == hand;
      s.target[a] = target;
    }
    strokes.push_back(s);
  }
  std::stable_sort(strokes.begin(), strokes.end(), [](const Stroke& a, const Stroke& b) { return a.onset < b.onset; });
  return strokes;
}

}  // namespace

SynthesizedPose synthesize_gestures(const ContentTimeline& content, const SpeakerStyle& style) {
  const std::size_t T = content.frames;
  SynthesizedPose out;
  Array2D<double> absolute(T, kPatsPoseColumns, 0.0);
  out.confidence = Array2D<double>(T, kPatsPoseColumns, 0.0);

  const BodyPoint rest = rest_point(style);
  const HandShape rest_shape = open_hand(0.45);
  const std::vector<Stroke> strokes = plan_strokes(content, style, rest);

  ContentRandom idle(content.content_seed, "idle");
  const double sway_phase = 2 * kPi * idle.uniform();
  const double breath_phase = 2 * kPi * idle.uniform();
  const double unit_px = 80.0 * style.body_scale;
  const double tilt = style.shoulder_tilt_deg * kPi / 180.0;

  // Smoothed jitter per coordinate: AR(1) with unit stationary variance, scaled by the style.
  ContentRandom noise_random(content.content_seed, "noise");
  std::vector<double> noise_state(kPatsPoseColumns, 0.0);
  for (double& v : noise_state) v = noise_random.normal();
  constexpr double kNoiseAr = 0.7;
  const double innovation = std::sqrt(1 - kNoiseAr * kNoiseAr);
  ContentRandom conf_random(content.content_seed, "confidence");

  std::size_t first_active = 0;
  for (std::size_t t = 0; t < T; ++t) {
    const double time = static_cast<double>(t) / kFps;
    FigureFrame f;
    f.unit_px = unit_px;
    f.tilt_rad = tilt + 0.01 * std::sin(2 * kPi * style.sway_frequency * time + sway_phase);
    f.turn = style.body_turn;
    f.neck_x = kFigureImageWidth / 2.0 + style.frame_offset_x +
               style.sway_amplitude * std::sin(2 * kPi * style.sway_frequency * time + sway_phase);
    f.neck_y = 250.0 + 1.5 * std::sin(2 * kPi * 0.25 * time + breath_phase) +
               0.3 * style.sway_amplitude * std::sin(4 * kPi * style.sway_frequency * time + sway_phase);
    f.elbow_out = {style.elbow_out, style.elbow_out};

    // Blend the active strokes per hand: weighted by their envelopes, normalised when they overlap.
    double weight[2] = {0, 0};
    BodyPoint sum[2] = {{0, 0}, {0, 0}};
    HandShape shape_sum[2];
    for (auto& h : shape_sum) {
      h.extension.fill(0.0);
      h.wrist_flex = 0;
    }
    double nod = 0;
    while (first_active < strokes.size() && strokes[first_active].end < time) ++first_active;
    for (std::size_t k = first_active; k < strokes.size() && strokes[k].onset < time; ++k) {
      const Stroke& s = strokes[k];
      const double e = s.envelope(time);
      if (e <= 0) continue;
      nod = std::max(nod, 0.06 * e * std::sqrt(style.amplitude));
      for (int a = 0; a < 2; ++a) {
        if (!s.hand[a]) continue;
        weight[a] += e;
        sum[a].x += e * (s.target[a].x - rest.x);
        sum[a].y += e * (s.target[a].y - rest.y);
        for (std::size_t q = 0; q < 5; ++q) shape_sum[a].extension[q] += e * (s.shape.extension[q] - rest_shape.extension[q]);
        shape_sum[a].wrist_flex += e * s.shape.wrist_flex;
      }
    }
    f.nod = nod;
    for (int a = 0; a < 2; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      const double norm = std::max(1.0, weight[a]);
      f.wrist[aa] = {rest.x + sum[a].x / norm, rest.y + sum[a].y / norm};
      f.hand[aa] = rest_shape;
      for (std::size_t q = 0; q < 5; ++q) f.hand[aa].extension[q] += shape_sum[a].extension[q] / norm;
      f.hand[aa].wrist_flex = shape_sum[a].wrist_flex / norm;
    }

    const FigureJoints j = pose_figure(f);
    for (int c = 0; c < kPatsPoseColumns; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      noise_state[cc] = kNoiseAr * noise_state[cc] + innovation * noise_random.normal();
      const int joint = c % kPatsSkeletonJoints;
      const bool is_x = c < kPatsSkeletonJoints;
      const double base = is_x ? j.x[static_cast<std::size_t>(joint)] : j.y[static_cast<std::size_t>(joint)];
      const double jitter = style.noise * noise_state[cc] * (joint >= pats_joint::kLHandRoot ? 0.5 : 1.0);
      absolute.at(t, cc) = base + jitter;
    }
    for (int joint = 0; joint < kPatsSkeletonJoints; ++joint) {
      const double body = joint < pats_joint::kLHandRoot ? 0.82 : 0.45;
      const double c = std::clamp(body + 0.15 * conf_random.uniform(), 0.0, 1.0);
      out.confidence.at(t, static_cast<std::size_t>(pats_x_column(joint))) = c;
      out.confidence.at(t, static_cast<std::size_t>(pats_y_column(joint))) = c;
    }
  }
  out.data = absolute_to_pats_relative(absolute);
  return out;
}

}  // namespace zsm::synth
