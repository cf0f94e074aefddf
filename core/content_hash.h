#pragma once
// Content hashes (XXH3-128, hex): of files (catalog change detection, checkpoints) and of bytes.
#include <cstddef>
#include <string>

namespace zsm {

std::string hash_bytes(const void* data, std::size_t size);
// Throws InputError when the file cannot be read.
std::string hash_file(const std::string& path);

}  // namespace zsm
