#include "synth/sentence_grammar.h"

#include "core/text_case.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace zsm::synth {
namespace {

using C = WordClass;
using R = Register;

std::vector<VocabularyWord> build_vocabulary() {
  std::vector<VocabularyWord> v;
  auto add = [&v](std::initializer_list<const char*> words, C c, R r) {
    for (const char* w : words) v.push_back({w, c, r, 0});
  };
  add({"the", "a", "this", "that", "every", "our", "your", "their"}, C::kFunction, R::kShared);
  add({"is", "was", "and", "but", "so", "of", "to", "in", "with", "about", "for", "then", "because", "we",
       "you", "they", "it", "think", "can", "will", "really", "just", "see", "like"},
      C::kFunction, R::kShared);
  add({"theory", "evidence", "history", "equation", "molecule", "century", "argument", "experiment", "model",
       "principle", "structure", "analysis"},
      C::kNoun, R::kLecture);
  add({"show", "guest", "audience", "night", "story", "joke", "movie", "party", "song", "weekend", "friend",
       "president"},
      C::kNoun, R::kTalkShow);
  add({"idea", "people", "world", "question", "time", "problem"}, C::kNoun, R::kShared);
  add({"explains", "suggests", "describes", "predicts", "measures", "demonstrates"}, C::kVerb, R::kLecture);
  add({"loves", "watched", "grabbed", "called", "crashed", "bought"}, C::kVerb, R::kTalkShow);
  add({"changes", "makes", "shows", "needs", "finds", "takes"}, C::kVerb, R::kShared);
  add({"important", "careful", "ancient", "chemical", "logical", "formal"}, C::kAdjective, R::kLecture);
  add({"crazy", "funny", "awesome", "weird", "famous", "terrible"}, C::kAdjective, R::kTalkShow);
  add({"simple", "strange", "new", "good", "different", "small"}, C::kAdjective, R::kShared);
  add({"clearly", "precisely", "honestly", "totally", "slowly", "suddenly"}, C::kAdverb, R::kShared);
  add({"up", "high", "above", "top", "rise"}, C::kUp, R::kShared);
  add({"big", "wide", "huge", "everything", "all", "whole"}, C::kWide, R::kShared);
  add({"I", "me", "my", "myself"}, C::kSelf, R::kShared);
  add({"no", "not", "never", "nothing"}, C::kNegation, R::kShared);
  const char* numbers[] = {"one", "two", "three", "four", "five"};
  for (int i = 0; i < 5; ++i) v.push_back({numbers[i], C::kNumber, R::kShared, i + 1});
  return v;
}

// Templates: literal words, or slots in braces naming a word class.
const std::vector<std::vector<std::string>>& templates() {
  static const std::vector<std::vector<std::string>> t = {
      {"{det}", "{adj}", "{noun}", "{verb}", "{det}", "{noun}"},
      {"I", "think", "the", "{noun}", "is", "{adj}"},
      {"{num}", "{noun}", "{verb}", "the", "{wide}", "{noun}"},
      {"we", "can", "{adv}", "rise", "above", "the", "{noun}"},
      {"that", "is", "not", "a", "{adj}", "{noun}"},
      {"my", "{noun}", "{verb}", "{det}", "{big}", "{noun}"},
      {"the", "{noun}", "{verb}", "{num}", "{adj}", "{noun}", "for", "me"},
      {"{det}", "{noun}", "was", "{adv}", "{adj}", "and", "{adj}"},
      {"you", "will", "never", "see", "a", "{noun}", "that", "high"},
      {"{det}", "{noun}", "{verb}", "everything", "about", "the", "{noun}"},
      {"so", "the", "{adj}", "{noun}", "{verb}", "{num}", "{noun}"},
      {"they", "just", "{verb}", "the", "{noun}", "up", "to", "the", "top"},
      {"nothing", "{verb}", "the", "{noun}", "like", "this", "{noun}"},
      {"it", "is", "a", "{wide}", "{noun}", "with", "{num}", "{noun}"},
  };
  return t;
}

WordClass slot_class(const std::string& slot) {
  static const std::map<std::string, WordClass> m = {
      {"{det}", C::kFunction}, {"{noun}", C::kNoun}, {"{verb}", C::kVerb},  {"{adj}", C::kAdjective},
      {"{adv}", C::kAdverb},   {"{num}", C::kNumber}, {"{wide}", C::kWide}, {"{big}", C::kWide}};
  auto it = m.find(slot);
  if (it == m.end()) throw std::logic_error("sentence grammar: unknown slot " + slot);
  return it->second;
}

}  // namespace

const char* word_class_name(WordClass c) {
  switch (c) {
    case C::kFunction: return "function";
    case C::kNoun: return "noun";
    case C::kVerb: return "verb";
    case C::kAdjective: return "adjective";
    case C::kAdverb: return "adverb";
    case C::kUp: return "up";
    case C::kWide: return "wide";
    case C::kSelf: return "self";
    case C::kNumber: return "number";
    case C::kNegation: return "negation";
  }
  return "?";
}

const std::vector<VocabularyWord>& vocabulary() {
  static const std::vector<VocabularyWord> v = build_vocabulary();
  return v;
}

int vocabulary_index(const std::string& word) {
  static const std::map<std::string, int> index = [] {
    std::map<std::string, int> m;
    const auto& v = vocabulary();
    for (std::size_t i = 0; i < v.size(); ++i) m.emplace(to_lower_ascii(v[i].text), static_cast<int>(i));
    return m;
  }();
  auto it = index.find(to_lower_ascii(word));
  return it == index.end() ? -1 : it->second;
}

std::string Sentence::text() const {
  std::string out;
  const auto& v = vocabulary();
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string w = v[static_cast<std::size_t>(words[i])].text;
    if (i == 0) w[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(w[0])));
    if (i) out += ' ';
    out += w;
  }
  out += '.';
  return out;
}

Sentence generate_sentence(ContentRandom& random, double talk_show_preference) {
  const auto& v = vocabulary();
  const auto& t = templates();
  const auto& tpl = t[random.below(t.size())];
  Sentence s;
  for (const std::string& item : tpl) {
    if (item.front() != '{') {
      const int idx = vocabulary_index(item);
      if (idx < 0) throw std::logic_error("sentence grammar: template word not in vocabulary: " + item);
      s.words.push_back(idx);
      continue;
    }
    const WordClass c = slot_class(item);
    // Register of this slot: the speaker's preference decides between the two specific pools;
    // shared words can always come.
    const double u = random.uniform();
    const Register wanted = u < talk_show_preference ? R::kTalkShow : R::kLecture;
    const bool allow_shared = random.uniform() < 0.35;
    std::vector<int> pool;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i].word_class != c) continue;
      if (v[i].register_ == wanted || v[i].register_ == R::kShared) {
        if (v[i].register_ == R::kShared && !allow_shared && c != C::kFunction && c != C::kNumber &&
            c != C::kWide && c != C::kAdverb)
          continue;
        pool.push_back(static_cast<int>(i));
      }
    }
    if (item == "{det}") {  // the eight determiners open the vocabulary
      pool.clear();
      for (int i = 0; i < 8; ++i) pool.push_back(i);
    }
    s.words.push_back(pool[random.below(pool.size())]);
  }
  return s;
}

}  // namespace zsm::synth
