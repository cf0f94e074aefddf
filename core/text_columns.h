#pragma once
// Left-aligned table columns for UTF-8 text: printf's %-24s pads by bytes, so a name such as
// "Zoë Smith" (10 bytes, 9 characters) shifted every column after it. Width here counts code
// points (a combining mark or a wide CJK character still counts one: good enough for names).
#include <cstddef>
#include <string>
#include <string_view>

namespace zsm {

inline std::size_t utf8_code_points(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;  // not a continuation byte
  return n;
}

// `text` and spaces up to `width` code points (as it is when it is wider).
inline std::string padded_column(std::string_view text, std::size_t width) {
  std::string out(text);
  const std::size_t n = utf8_code_points(text);
  if (n < width) out.append(width - n, ' ');
  return out;
}

}  // namespace zsm
