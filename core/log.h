#pragma once
// Logging and progress. On a terminal (stderr is a tty) progress is a redrawn bar; otherwise it is
// a plain log line every few percent, so batch logs stay readable.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace zsm {

enum class LogLevel { kQuiet = 0, kInfo = 1, kDebug = 2 };

void set_log_level(LogLevel level);
LogLevel log_level();

void log_info(const std::string& message);
void log_warn(const std::string& message);
void log_error(const std::string& message);
void log_debug(const std::string& message);

bool stderr_is_terminal();

class ProgressBar {
 public:
  // How progress goes out: a bar redrawn in place (a terminal), or a plain log line per 10 % step
  // and one at 100 % (logs, pipes). kAuto picks by whether stderr is a terminal.
  enum class Style { kAuto, kTerminal, kPlainLines };
  ProgressBar(std::string label, std::size_t total, Style style = Style::kAuto);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Thread-safe. `status` is a short text shown after the counts (losses, failures, ...).
  void advance(std::size_t n = 1, const std::string& status = "");
  void set_status(const std::string& status);
  void finish();

 private:
  void draw_locked(bool force);

  std::mutex mutex_;
  std::string label_;
  std::string status_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool terminal_;
  bool finished_ = false;
  int last_logged_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace zsm
