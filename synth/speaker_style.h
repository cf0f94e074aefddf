#pragma once
// A synthetic speaker: the style parameters that make its gestures, voice and words its own.
// Drawn from a seeded distribution and written to style_params.csv, so style is a known number.
#include <cstdint>
#include <string>
#include <vector>

namespace zsm::synth {

enum class DominantHand : int { kRight = 0, kLeft = 1, kBoth = 2 };
const char* dominant_hand_name(DominantHand h);

struct SpeakerStyle {
  std::string name;         // "syn_<adjective>"
  bool unseen = false;      // held out of training (zero-shot targets)

  // Gesture style.
  double amplitude = 1.0;        // spatial extent of strokes (multiplier, about 0.5 .. 2)
  double stroke_duration = 0.35; // seconds from stroke onset to apex (so velocity and jerk)
  double gesture_rate = 0.5;     // chance that a stressed word carries a stroke
  DominantHand dominant_hand = DominantHand::kRight;
  double rest_height = 0.0;      // 0: hands low at the hips, 1: hands at chest height
  double elbow_out = 0.5;        // 0: elbows in at the sides, 1: elbows out
  double shoulder_tilt_deg = 0.0;// body orientation: tilt of the shoulder line in the image
  double body_turn = 0.0;        // body orientation: turn about the vertical axis (radians, as seen in 2D)
  double sway_amplitude = 4.0;   // idle sway of the upper body, pixels
  double sway_frequency = 0.25;  // Hz
  double noise = 1.0;            // pose jitter, pixels (smoothed)
  double body_scale = 1.0;       // framing: size of the figure in the image
  double frame_offset_x = 0.0;   // framing: horizontal position of the neck, pixels from centre

  // Speech style (espeak-ng).
  std::string voice = "en-us+m3";  // voice and variant
  int pitch = 50;                  // espeakPITCH, 0..100
  int pitch_range = 50;            // espeakRANGE, 0..100
  int rate_wpm = 170;              // espeakRATE, words per minute

  // Lexical style: chance that a register-specific word comes from the talk-show pool rather
  // than the lecture pool.
  double talk_show_preference = 0.5;
};

// `count` speakers drawn from `seed`; `unseen` of them, chosen by the seed, marked unseen.
// Names are unique. Consecutive speakers are pushed apart in amplitude and stroke duration so
// that styles differ visibly.
std::vector<SpeakerStyle> sample_speaker_styles(int count, int unseen, std::uint64_t seed);

// style_params.csv: header and one row per speaker, every parameter as a column.
std::string style_params_csv_header();
std::string style_params_csv_row(const SpeakerStyle& style);

}  // namespace zsm::synth
