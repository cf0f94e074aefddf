#include "synth/synthetic_text_features.h"

#include <algorithm>
#include <cmath>

#include "core/pats_interval.h"
#include "synth/content_random.h"

namespace zsm::synth {
namespace {

// Per word: a class vector plus half a word vector, `dim` wide, from named streams.
template <typename T>
std::vector<std::vector<T>> build_word_vectors(std::size_t dim, const char* class_stream, const char* word_stream) {
  const auto& vocab = vocabulary();
  std::vector<std::vector<double>> class_vectors(kWordClassCount, std::vector<double>(dim));
  for (int c = 0; c < kWordClassCount; ++c) {
    ContentRandom r(static_cast<std::uint64_t>(c), class_stream);
    for (double& v : class_vectors[static_cast<std::size_t>(c)]) v = r.normal();
  }
  std::vector<std::vector<T>> out(vocab.size(), std::vector<T>(dim));
  for (std::size_t w = 0; w < vocab.size(); ++w) {
    ContentRandom r(w, word_stream);
    const auto& cv = class_vectors[static_cast<std::size_t>(vocab[w].word_class)];
    for (std::size_t d = 0; d < dim; ++d) out[w][d] = static_cast<T>(cv[d] + 0.5 * r.normal());
  }
  return out;
}

}  // namespace

const std::vector<float>& synthetic_word_vector(int vocabulary_index) {
  static const auto vectors = build_word_vectors<float>(kBertDim, "bert-class", "bert-word");
  return vectors.at(static_cast<std::size_t>(vocabulary_index));
}

const std::vector<double>& synthetic_w2v_vector(int vocabulary_index) {
  static const auto vectors = build_word_vectors<double>(kW2vDim, "w2v-class", "w2v-word");
  return vectors.at(static_cast<std::size_t>(vocabulary_index));
}

SyntheticTextFeatures synthetic_text_features(const ContentTimeline& content) {
  const std::size_t T = content.frames;
  SyntheticTextFeatures out;
  out.tokens.assign(T, kPadTokenId);
  out.bert = Array2D<float>(T, kBertDim, 0.0f);
  out.w2v = Array2D<double>(T, kW2vDim, 0.0);
  const auto& words = content.words;
  for (std::size_t w = 0; w < words.size(); ++w) {
    const auto from = static_cast<std::size_t>(std::floor(words[w].start_s * 15.0));
    const std::size_t to = w + 1 < words.size() ? static_cast<std::size_t>(std::floor(words[w + 1].start_s * 15.0)) : T;
    const auto& vec = synthetic_word_vector(words[w].vocabulary_index);
    const auto& w2v = synthetic_w2v_vector(words[w].vocabulary_index);
    for (std::size_t t = from; t < std::min(to, T); ++t) {
      out.tokens[t] = kFirstWordTokenId + words[w].vocabulary_index;
      std::copy(vec.begin(), vec.end(), out.bert.row(t));
      std::copy(w2v.begin(), w2v.end(), out.w2v.row(t));
    }
  }
  return out;
}

}  // namespace zsm::synth
