#pragma once
// Small text helpers shared by the readers (CSV fields, word timings, folder listings).
#include <string>
#include <string_view>

namespace zsm {

// ASCII lower case.
std::string to_lower_ascii(std::string s);
// Without leading and trailing white space.
std::string trim_whitespace(const std::string& s);
// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF):
// names that go into JSON (checkpoints, banks, --json) must be; a Latin-1 CSV's are not.
bool is_utf8(const std::string& s);
// An id written as a whole number with a zero fraction ("102000.0", as pandas writes an integer
// column that has a missing value) as the whole number ("102000"); any other text as it is. PATS
// interval ids are whole numbers or cmu...-style names, never decimals.
std::string whole_number_id(const std::string& s);
// `text` with every occurrence of `from` (not empty) replaced by `to`, left to right, never
// within a replacement.
std::string replace_all(std::string text, const std::string& from, const std::string& to);

// "1 video", "3 videos", "0 videos": a count with its noun (`singular` + "s" unless n is 1), or
// with `plural` when the noun is irregular ("1 stimulus", "2 stimuli").
template <class Count>
std::string counted(Count n, std::string_view singular, std::string_view plural = {}) {
  std::string out = std::to_string(n) + " ";
  if (n == 1) return out.append(singular);
  return plural.empty() ? out.append(singular).append("s") : out.append(plural);
}

}  // namespace zsm
