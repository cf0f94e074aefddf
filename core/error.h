#pragma once
// Errors a user can cause (bad file, missing key, wrong flag). They carry a message that says
// what, where and what to do; batches catch them, record them and go on.
#include <stdexcept>
#include <string>

namespace zsm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input file is unusable: names the file and the problem.
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem), path_(path), problem_(problem) {}
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

// A media file has no stream of the kind asked for (problem() "has no audio stream"): callers that
// go on without it (the video's audio is optional) catch this type, not the text.
class MissingStreamError : public InputError {
 public:
  using InputError::InputError;
};

// Exit statuses shared by every subcommand.
enum ExitStatus : int { kExitOk = 0, kExitFailures = 1, kExitUsage = 2 };

}  // namespace zsm
