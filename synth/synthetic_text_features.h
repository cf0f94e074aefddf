#pragma once
// text/tokens and text/bert for synthetic intervals. text/bert is NOT BERT (no BERT weights can
// be fetched here): each word is one word piece whose 768-d vector is a fixed pseudo-random
// vector of its word class plus a smaller one of the word itself, so word classes (and so
// meaning) are learnable. Frame layout as PATS: a word spans from its start frame to the next
// word's start frame; frames before the first word carry the [PAD] token and a zero vector.
#include <cstdint>
#include <vector>

#include "core/array2d.h"
#include "synth/content_timeline.h"

namespace zsm::synth {

// Written to the interval file's root attributes.
inline constexpr const char* kSyntheticBertNote =
    "synthetic: not BERT. One word piece per word; vector = fixed pseudo-random vector of the word's class + "
    "0.5 x fixed pseudo-random vector of the word (zsm synth/synthetic_text_features.h)";

inline constexpr const char* kSyntheticW2vNote =
    "synthetic: not word2vec. 300-d fixed pseudo-random vector of the word's class + 0.5 x one of the word "
    "(zsm synth/synthetic_text_features.h)";
inline constexpr std::size_t kW2vDim = 300;

struct SyntheticTextFeatures {
  std::vector<std::int64_t> tokens;  // (T,)
  Array2D<float> bert;               // (T, 768)
  Array2D<double> w2v;               // (T, 300), the word behind each frame
};

SyntheticTextFeatures synthetic_text_features(const ContentTimeline& content);

// The 768-d "bert" and 300-d "w2v" vectors of one vocabulary word.
const std::vector<float>& synthetic_word_vector(int vocabulary_index);
const std::vector<double>& synthetic_w2v_vector(int vocabulary_index);

}  // namespace zsm::synth
