#pragma once
// Word timings from speech recognition or forced alignment: which word is spoken when.
// Two formats are read:
//  - pocketsphinx JSON (`pocketsphinx align` / `pocketsphinx single` output): an object per
//    utterance, one after another or one per line, each with "w": [{"t": word, "b": begin s,
//    "d": duration s}, ...]. Silence and filler entries (<sil>, <s>, </s>, [NOISE], ++...++) are
//    dropped and pronunciation-variant suffixes such as "(2)" are removed.
//  - CSV with a header naming the columns word, start, end (seconds; any order, other columns
//    ignored).
#include <string>
#include <vector>

#include "core/word_timing.h"

namespace zsm {

// Both throw InputError naming the file and, for CSV, the line; also when the words are not in time
// order (word pieces count them in the file's order, so they are not sorted).
std::vector<WordTiming> read_pocketsphinx_alignment(const std::string& path);
std::vector<WordTiming> read_word_timings_csv(const std::string& path);

// By extension: .json -> pocketsphinx, .csv -> CSV (InputError otherwise).
std::vector<WordTiming> read_word_timings(const std::string& path);

// "and(2)" -> "and"; true for "<sil>", "<s>", "</s>", "[NOISE]", "++UH++" (not words).
std::string strip_pronunciation_variant(const std::string& word);
bool is_silence_or_filler(const std::string& word);

}  // namespace zsm
