#include "core/log.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace zsm {
namespace {
std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};
std::mutex g_stderr_mutex;

void emit(const char* tag, const std::string& message) {
  std::lock_guard lock(g_stderr_mutex);
  std::fprintf(stderr, "zsm-pipeline: %s%s\n", tag, message.c_str());
}
}  // namespace

void set_log_level(LogLevel level) { g_level = static_cast<int>(level); }
LogLevel log_level() { return static_cast<LogLevel>(g_level.load()); }

void log_info(const std::string& message) {
  if (g_level >= static_cast<int>(LogLevel::kInfo)) emit("", message);
}
void log_warn(const std::string& message) { emit("warning: ", message); }
void log_error(const std::string& message) { emit("error: ", message); }
void log_debug(const std::string& message) {
  if (g_level >= static_cast<int>(LogLevel::kDebug)) emit("debug: ", message);
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, std::size_t total, Style style)
    : label_(std::move(label)),
      total_(total),
      terminal_((style == Style::kTerminal || (style == Style::kAuto && stderr_is_terminal())) && log_level() != LogLevel::kQuiet),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::size_t n, const std::string& status) {
  std::lock_guard lock(mutex_);
  done_ += n;
  if (!status.empty()) status_ = status;
  draw_locked(done_ >= total_);
}

void ProgressBar::set_status(const std::string& status) {
  std::lock_guard lock(mutex_);
  status_ = status;
  draw_locked(false);
}

void ProgressBar::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (terminal_) {
    draw_locked(true);
    std::lock_guard out(g_stderr_mutex);
    std::fputc('\n', stderr);
  }
}

void ProgressBar::draw_locked(bool force) {
  if (log_level() == LogLevel::kQuiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int percent = total_ == 0 ? 100 : static_cast<int>(100.0 * static_cast<double>(done_) / static_cast<double>(total_));
  if (terminal_) {
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::lock_guard out(g_stderr_mutex);
    std::fprintf(stderr, "\r%s [%s] %zu/%zu %3d%% %.0fs %s\x1b[K", label_.c_str(), bar.c_str(), done_,
                 total_, percent, elapsed, status_.c_str());
    std::fflush(stderr);
  } else {
    // Plain logs: a line per 10 % step, at most one every 5 s, and always the line at 100 %.
    const int step = percent / 10 * 10;
    const bool complete = done_ >= total_;
    if (complete) {
      if (last_logged_percent_ >= 100) return;
    } else if (step <= last_logged_percent_ || now - last_draw_ < std::chrono::seconds(5)) {
      return;
    }
    last_logged_percent_ = complete ? 100 : step;
    last_draw_ = now;
    std::lock_guard out(g_stderr_mutex);
    std::fprintf(stderr, "zsm-pipeline: %s %zu/%zu (%d%%, %.1fs) %s\n", label_.c_str(), done_, total_,
                 step, elapsed, status_.c_str());
  }
}

}  // namespace zsm
