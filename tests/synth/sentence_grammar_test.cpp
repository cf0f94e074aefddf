#include "synth/sentence_grammar.h"

#include <gtest/gtest.h>

#include <set>

namespace zsm::synth {
namespace {

std::set<Register> registers_used(double preference, int sentences) {
  ContentRandom r(7, "test");
  std::set<Register> used;
  for (int i = 0; i < sentences; ++i)
    for (int w : generate_sentence(r, preference).words) used.insert(vocabulary()[static_cast<std::size_t>(w)].register_);
  return used;
}

TEST(SentenceGrammar, LexicalPreferencePicksTheRegister) {
  const auto lecture = registers_used(0.0, 300);
  const auto show = registers_used(1.0, 300);
  EXPECT_TRUE(lecture.count(Register::kLecture));
  EXPECT_FALSE(lecture.count(Register::kTalkShow));
  EXPECT_TRUE(show.count(Register::kTalkShow));
  EXPECT_FALSE(show.count(Register::kLecture));
}

TEST(SentenceGrammar, SameRandomStreamSameSentence) {
  ContentRandom a(42, "s"), b(42, "s"), c(43, "s");
  const std::string sa = generate_sentence(a, 0.5).text();
  EXPECT_EQ(sa, generate_sentence(b, 0.5).text());
  bool differs = false;
  for (int i = 0; i < 5 && !differs; ++i) differs = generate_sentence(c, 0.5).text() != sa;
  EXPECT_TRUE(differs);
}

TEST(SentenceGrammar, EveryShapeClassOccurs) {
  ContentRandom r(1, "classes");
  std::set<WordClass> seen;
  for (int i = 0; i < 400; ++i)
    for (int w : generate_sentence(r, 0.5).words) seen.insert(vocabulary()[static_cast<std::size_t>(w)].word_class);
  for (WordClass c : {WordClass::kUp, WordClass::kWide, WordClass::kSelf, WordClass::kNumber, WordClass::kNegation,
                      WordClass::kNoun, WordClass::kVerb, WordClass::kAdjective})
    EXPECT_TRUE(seen.count(c)) << word_class_name(c);
}

TEST(SentenceGrammar, TextIsCapitalisedWithAPeriod) {
  Sentence s;
  s.words = {vocabulary_index("the"), vocabulary_index("big"), vocabulary_index("idea")};
  EXPECT_EQ(s.text(), "The big idea.");
  EXPECT_EQ(vocabulary_index("nonexistentword"), -1);
  EXPECT_EQ(vocabulary()[static_cast<std::size_t>(vocabulary_index("three"))].number_value, 3);
}

}  // namespace
}  // namespace zsm::synth
