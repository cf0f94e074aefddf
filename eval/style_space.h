#pragma once
// Whether a style bank's space generalises (issue 14's checks, reported by `evaluate`):
//   - nearest mean: for each segment vector, the speaker whose mean style is nearest by cosine,
//     counted per condition (seen, unseen) as how often it is the segment's own speaker;
//   - structure: the Spearman rank correlation, over speaker pairs, between the cosine distance of
//     their mean styles and the distance of their known style parameters (each parameter
//     standardised over the speakers), where the corpus has them (the synthetic corpus'
//     style_params.csv).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm {

struct StyleSpaceCheck {
  std::map<std::string, std::size_t> own, segments;  // by condition: nearest mean is the own speaker / all
  double spearman = 0;            // NaN when fewer than 3 speakers have parameters
  std::size_t speaker_pairs = 0;  // pairs the correlation is over
};

// `vectors` row r belongs to speakers[speaker_of_row[r]]; means[s] and condition_of[speakers[s]]
// describe speaker s; `parameters`: speaker -> its style parameters (all the same length; may
// lack speakers, which the correlation leaves out).
StyleSpaceCheck check_style_space(const Array2D<float>& vectors, const std::vector<std::uint32_t>& speaker_of_row,
                                  const std::vector<std::string>& speakers, const std::vector<std::vector<float>>& means,
                                  const std::map<std::string, std::string>& condition_of,
                                  const std::map<std::string, std::vector<double>>& parameters);

// Spearman's rank correlation of two equally long lists (ties get their mean rank); NaN when
// shorter than 3 or when either list is constant.
double spearman_correlation(const std::vector<double>& a, const std::vector<double>& b);

// The gesture style parameters of a synthetic corpus' style_params.csv (synth/speaker_style.h:
// amplitude, stroke_duration, gesture_rate, rest_height, elbow_out, shoulder_tilt_deg, body_turn,
// sway_amplitude, sway_frequency, noise, and dominant_hand as three 0/1 columns; not the framing
// (body_scale, frame_offset_x), which pose normalisation removes, nor the voice). Empty when the
// file does not exist; InputError naming the file and line for a malformed one.
std::map<std::string, std::vector<double>> read_gesture_style_parameters(const std::string& path);

}  // namespace zsm
