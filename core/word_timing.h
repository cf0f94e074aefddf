#pragma once
// A word and when it is spoken (from speech recognition or forced alignment; the readers are in
// storage/word_timings.h).
#include <string>

namespace zsm {

struct WordTiming {
  std::string word;
  double start = 0;  // seconds
  double end = 0;    // seconds, >= start
};

}  // namespace zsm
