#pragma once
// Shared by the libFuzzer targets (fuzz/*_fuzz.cpp). The parsers' contract is that bad input is a
// zsm::Error (InputError naming the file); any other exception escaping, a crash or a sanitizer
// report is a finding. Parsers that take a path get the input through one temporary file per
// process (in /dev/shm when it exists: no disk writes per execution).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace zsm_fuzz {

inline std::string scratch_path(const char* extension) {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  return std::string(dir) + "/zsm-fuzz-" + std::to_string(::getpid()) + extension;
}

// Writes the input to the scratch file and returns its path (aborts when it cannot: not a finding
// of the parser, but the run would otherwise be meaningless).
inline const std::string& write_scratch(const char* extension, const std::uint8_t* data, std::size_t size) {
  static const std::string path = scratch_path(extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

// What storage/word_timings.h promises of the words either reader returns (finite times in
// seconds, end >= start, sorted by start); a broken promise is a finding.
template <typename Words>
void check_word_timings(const Words& words) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (!std::isfinite(words[i].start) || !std::isfinite(words[i].end)) __builtin_trap();
    if (!(words[i].end >= words[i].start)) __builtin_trap();
    if (i > 0 && words[i].start < words[i - 1].start) __builtin_trap();
  }
}

}  // namespace zsm_fuzz
