#pragma once
// Small text helpers shared by the readers (CSV fields, word timings, folder listings).
#include <string>

namespace zsm {

// ASCII lower case.
std::string to_lower_ascii(std::string s);
// Without leading and trailing white space.
std::string trim_whitespace(const std::string& s);
// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF):
// names that go into JSON (checkpoints, banks, --json) must be; a Latin-1 CSV's are not.
bool is_utf8(const std::string& s);

}  // namespace zsm
