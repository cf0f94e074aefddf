#pragma once
// The characters a style spec (model/style_spec.h) gives a meaning to: '#' starts a vector id, '+'
// joins terms and '*' weighs one. A speaker's name holds none of them (the style bank refuses such
// names), so a text that holds one is a mix or a vector, not one speaker.
#include <string_view>

namespace zsm {

inline constexpr std::string_view kStyleSpecOperators = "#+*";

inline bool holds_style_spec_operator(std::string_view text) { return text.find_first_of(kStyleSpecOperators) != std::string_view::npos; }

}  // namespace zsm
