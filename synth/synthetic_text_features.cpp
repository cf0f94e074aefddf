#include "synth/synthetic_text_features.h"

#include <algorithm>
#include <cmath>

#include "storage/pats_interval.h"
#include "synth/content_random.h"

namespace zsm::synth {
namespace {

std::vector<std::vector<float>> build_word_vectors() {
  const auto& vocab = vocabulary();
  std::vector<std::vector<float>> class_vectors(kWordClassCount, std::vector<float>(kBertDim));
  for (int c = 0; c < kWordClassCount; ++c) {
    ContentRandom r(static_cast<std::uint64_t>(c), "bert-class");
    for (float& v : class_vectors[static_cast<std::size_t>(c)]) v = static_cast<float>(r.normal());
  }
  std::vector<std::vector<float>> out(vocab.size(), std::vector<float>(kBertDim));
  for (std::size_t w = 0; w < vocab.size(); ++w) {
    ContentRandom r(w, "bert-word");
    const auto& cv = class_vectors[static_cast<std::size_t>(vocab[w].word_class)];
    for (std::size_t d = 0; d < static_cast<std::size_t>(kBertDim); ++d)
      out[w][d] = cv[d] + 0.5f * static_cast<float>(r.normal());
  }
  return out;
}

}  // namespace

const std::vector<float>& synthetic_word_vector(int vocabulary_index) {
  static const std::vector<std::vector<float>> vectors = build_word_vectors();
  return vectors.at(static_cast<std::size_t>(vocabulary_index));
}

SyntheticTextFeatures synthetic_text_features(const ContentTimeline& content) {
  const std::size_t T = content.frames;
  SyntheticTextFeatures out;
  out.tokens.assign(T, kPadTokenId);
  out.bert = Array2D<float>(T, kBertDim, 0.0f);
  const auto& words = content.words;
  for (std::size_t w = 0; w < words.size(); ++w) {
    const auto from = static_cast<std::size_t>(std::floor(words[w].start_s * 15.0));
    const std::size_t to = w + 1 < words.size() ? static_cast<std::size_t>(std::floor(words[w + 1].start_s * 15.0)) : T;
    const auto& vec = synthetic_word_vector(words[w].vocabulary_index);
    for (std::size_t t = from; t < std::min(to, T); ++t) {
      out.tokens[t] = kFirstWordTokenId + words[w].vocabulary_index;
      std::copy(vec.begin(), vec.end(), out.bert.row(t));
    }
  }
  return out;
}

}  // namespace zsm::synth
