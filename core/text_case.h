#pragma once
// Small text helpers shared by the readers (CSV fields, word timings, folder listings).
#include <string>

namespace zsm {

// ASCII lower case.
std::string to_lower_ascii(std::string s);
// Without leading and trailing white space.
std::string trim_whitespace(const std::string& s);

}  // namespace zsm
