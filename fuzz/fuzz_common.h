#pragma once
// Shared by the libFuzzer targets (fuzz/*_fuzz.cpp). The parsers' contract is that bad input is a
// zsm::Error (InputError naming the file); any other exception escaping, a crash or a sanitizer
// report is a finding. Parsers that take a path get the input through one temporary file per
// process (in /dev/shm when it exists: no disk writes per execution).
#include <unistd.h>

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

}  // namespace zsm_fuzz
