#pragma once
// A fresh directory under the system temp dir, removed when the object goes away.
#include <filesystem>
#include <string>

namespace zsm::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "zsm_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  std::filesystem::path operator/(const std::string& rel) const { return path_ / rel; }

 private:
  std::filesystem::path path_;
};

// `s` in single quotes, for a shell command line (s holds no single quote).
std::string quote(const std::string& s);
// The whole content of a text file (empty when it cannot be read).
std::string read_text(const std::filesystem::path& path);

// Runs a shell command, captures stdout (and stderr when merge_stderr), returns the exit status.
int run_command(const std::string& command, std::string* output, bool merge_stderr = false);

// Absolute path of the zsm-pipeline binary under test, and of the shared fixtures folder.
std::string binary_path();
std::string fixtures_dir();
// Absolute path of the checkout under test (its configs/ and scripts/).
std::string source_dir();

}  // namespace zsm::testing
