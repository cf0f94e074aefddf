#include "synth/speaker_style.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "synth/content_random.h"

namespace zsm::synth {
namespace {

const char* const kNameWords[] = {"amber", "brisk", "calm", "dusky", "eager", "fiery", "gentle", "hasty",
                                  "ivory", "jolly", "keen", "lively", "mellow", "nimble", "odd", "proud",
                                  "quiet", "rusty", "sunny", "tidy", "upbeat", "vivid", "witty", "zesty"};
constexpr int kNameWordCount = static_cast<int>(sizeof(kNameWords) / sizeof(kNameWords[0]));

const char* const kVoices[] = {"en-us+m1", "en-us+m3", "en-us+m7", "en-us+f2", "en-us+f4",
                               "en+m2",    "en+m4",    "en+f1",    "en+f3",    "en+m6"};
constexpr int kVoiceCount = static_cast<int>(sizeof(kVoices) / sizeof(kVoices[0]));

std::string fixed(double v, int digits = 4) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace

const char* dominant_hand_name(DominantHand h) {
  switch (h) {
    case DominantHand::kRight: return "right";
    case DominantHand::kLeft: return "left";
    case DominantHand::kBoth: return "both";
  }
  return "?";
}

std::vector<SpeakerStyle> sample_speaker_styles(int count, int unseen, std::uint64_t seed) {
  std::vector<SpeakerStyle> out;
  if (count <= 0) return out;
  ContentRandom r(seed, "speaker-styles");
  // Amplitude and stroke duration are spread over their ranges by stratified draws in a shuffled
  // order, so any two speakers differ and the set covers small and large, slow and fast.
  auto stratified = [&r](int n, double lo, double hi, bool log_scale) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double q = (i + r.uniform(0.2, 0.8)) / n;
      v[static_cast<std::size_t>(i)] = log_scale ? lo * std::pow(hi / lo, q) : lo + (hi - lo) * q;
    }
    for (int i = n - 1; i > 0; --i) std::swap(v[static_cast<std::size_t>(i)], v[r.below(static_cast<std::uint64_t>(i) + 1)]);
    return v;
  };
  const auto amplitudes = stratified(count, 0.45, 2.0, true);
  const auto strokes = stratified(count, 0.18, 0.6, true);
  const auto rates = stratified(count, 0.25, 0.85, false);
  std::vector<int> name_order(kNameWordCount);
  std::iota(name_order.begin(), name_order.end(), 0);
  for (int i = kNameWordCount - 1; i > 0; --i) std::swap(name_order[static_cast<std::size_t>(i)], name_order[r.below(static_cast<std::uint64_t>(i) + 1)]);

  for (int i = 0; i < count; ++i) {
    SpeakerStyle s;
    const auto idx = static_cast<std::size_t>(i);
    s.name = "syn_" + std::string(kNameWords[name_order[idx % kNameWordCount]]);
    if (i >= kNameWordCount) s.name += std::to_string(i / kNameWordCount + 1);
    s.amplitude = amplitudes[idx];
    s.stroke_duration = strokes[idx];
    s.gesture_rate = rates[idx];
    const double hand = r.uniform();
    s.dominant_hand = hand < 0.5 ? DominantHand::kRight : (hand < 0.75 ? DominantHand::kLeft : DominantHand::kBoth);
    s.rest_height = r.uniform() < 0.5 ? r.uniform(0.0, 0.2) : r.uniform(0.75, 1.0);
    s.elbow_out = r.uniform();
    s.shoulder_tilt_deg = r.uniform(-7.0, 7.0);
    s.body_turn = r.uniform(-0.45, 0.45);
    s.sway_amplitude = r.uniform(0.5, 10.0);
    s.sway_frequency = r.uniform(0.12, 0.45);
    s.noise = r.uniform(0.3, 1.5);
    s.body_scale = r.uniform(0.85, 1.15);
    s.frame_offset_x = r.uniform(-60.0, 60.0);
    s.voice = kVoices[r.below(kVoiceCount)];
    s.pitch = static_cast<int>(r.uniform(25.0, 75.0));
    s.pitch_range = static_cast<int>(r.uniform(30.0, 80.0));
    s.rate_wpm = static_cast<int>(r.uniform(140.0, 210.0));
    s.talk_show_preference = r.uniform() < 0.5 ? r.uniform(0.0, 0.25) : r.uniform(0.75, 1.0);
    // Parameters are kept at the precision style_params.csv writes, so the file is exact.
    for (double* v : {&s.amplitude, &s.stroke_duration, &s.gesture_rate, &s.rest_height, &s.elbow_out,
                      &s.shoulder_tilt_deg, &s.body_turn, &s.sway_amplitude, &s.sway_frequency, &s.noise,
                      &s.body_scale, &s.frame_offset_x, &s.talk_show_preference})
      *v = std::round(*v * 1e4) / 1e4;
    out.push_back(s);
  }
  // Unseen speakers: a seeded choice.
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  for (int i = count - 1; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[r.below(static_cast<std::uint64_t>(i) + 1)]);
  for (int k = 0; k < std::clamp(unseen, 0, count); ++k) out[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].unseen = true;
  return out;
}

std::string style_params_csv_header() {
  return "speaker,condition,amplitude,stroke_duration,gesture_rate,dominant_hand,rest_height,elbow_out,"
         "shoulder_tilt_deg,body_turn,sway_amplitude,sway_frequency,noise,body_scale,frame_offset_x,voice,pitch,"
         "pitch_range,rate_wpm,talk_show_preference";
}

std::string style_params_csv_row(const SpeakerStyle& s) {
  std::ostringstream o;
  o << s.name << ',' << (s.unseen ? "unseen" : "seen") << ',' << fixed(s.amplitude) << ',' << fixed(s.stroke_duration)
    << ',' << fixed(s.gesture_rate) << ',' << dominant_hand_name(s.dominant_hand) << ',' << fixed(s.rest_height) << ','
    << fixed(s.elbow_out) << ',' << fixed(s.shoulder_tilt_deg) << ',' << fixed(s.body_turn) << ','
    << fixed(s.sway_amplitude) << ',' << fixed(s.sway_frequency) << ',' << fixed(s.noise) << ','
    << fixed(s.body_scale) << ',' << fixed(s.frame_offset_x) << ',' << s.voice << ',' << s.pitch << ','
    << s.pitch_range << ',' << s.rate_wpm << ',' << fixed(s.talk_show_preference);
  return o.str();
}

}  // namespace zsm::synth
