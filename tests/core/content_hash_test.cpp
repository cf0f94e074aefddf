#include "core/content_hash.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace zsm {
namespace {

TEST(ContentHash, FileHashEqualsBytesHashAndChangesWithContent) {
  const auto path = std::filesystem::temp_directory_path() / "zsm_hash_test.bin";
  {
    std::ofstream out(path, std::ios::binary);
    out << "hello gestures";
  }
  const std::string text = "hello gestures";
  EXPECT_EQ(hash_file(path.string()), hash_bytes(text.data(), text.size()));
  EXPECT_EQ(hash_bytes(text.data(), text.size()).size(), 32u);
  EXPECT_NE(hash_bytes("a", 1), hash_bytes("b", 1));
  std::filesystem::remove(path);
}

TEST(ContentHash, MissingFileIsInputErrorNamingTheFile) {
  try {
    hash_file("/nonexistent/zsm.bin");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/zsm.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace zsm
