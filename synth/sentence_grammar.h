#pragma once
// The shared vocabulary and the sentence grammar of the synthetic corpus. Every word has a class
// (which drives gesture shapes: up/high raises a hand, big/wide spreads the arms, I/me goes to the
// chest, numbers count on the dominant hand) and a register (lecture, talk show or shared), so a
// speaker's lexical preference shows in the text as the paper assumes.
#include <cstdint>
#include <string>
#include <vector>

#include "synth/content_random.h"

namespace zsm::synth {

enum class WordClass : int {
  kFunction = 0,
  kNoun,
  kVerb,
  kAdjective,
  kAdverb,
  kUp,        // up, high, above, top, rise: raises a hand
  kWide,      // big, wide, huge, everything, all: spreads the arms
  kSelf,      // I, me, my: the hand goes to the chest
  kNumber,    // one .. five: counts on the dominant hand
  kNegation,  // no, not, never: a sweep outward
};
inline constexpr int kWordClassCount = 10;
const char* word_class_name(WordClass c);

enum class Register : int { kShared = 0, kLecture = 1, kTalkShow = 2 };

struct VocabularyWord {
  std::string text;
  WordClass word_class;
  Register register_;
  int number_value;  // 1..5 for kNumber, else 0
};

// The whole vocabulary, in a fixed order. A word's token id is kFirstWordTokenId + its index.
const std::vector<VocabularyWord>& vocabulary();
inline constexpr std::int64_t kPadTokenId = 0;
inline constexpr std::int64_t kUnknownTokenId = 100;
inline constexpr std::int64_t kFirstWordTokenId = 1000;

// Index of a word (case-insensitive) in vocabulary(), or -1.
int vocabulary_index(const std::string& word);

// One sentence: its words (vocabulary indices) in order.
struct Sentence {
  std::vector<int> words;
  std::string text() const;  // words joined by spaces, first letter capitalised, final period
};

// Draws one sentence from the grammar. `talk_show_preference` in [0, 1] is the chance that a
// register-specific slot takes a talk-show word rather than a lecture word.
Sentence generate_sentence(ContentRandom& random, double talk_show_preference);

}  // namespace zsm::synth
