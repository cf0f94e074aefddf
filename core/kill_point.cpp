#include "core/kill_point.h"

#include <signal.h>

#include <atomic>
#include <charconv>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/log.h"

namespace zsm {
namespace {

struct KillAt {
  std::string stage;  // empty: no kill point is armed
  unsigned long count = 0;
};

KillAt parse_kill_at() {
  const char* env = std::getenv("ZSM_TEST_KILL_AT");
  if (env == nullptr || *env == '\0') return {};
  const std::string_view v(env);
  const auto colon = v.rfind(':');
  unsigned long n = 0;
  if (colon != std::string_view::npos && colon > 0) {
    const auto digits = v.substr(colon + 1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec == std::errc() && end == digits.data() + digits.size() && n > 0) return {std::string(v.substr(0, colon)), n};
  }
  log_warn("ZSM_TEST_KILL_AT=" + std::string(v) + " is not STAGE:N (N >= 1): ignored");
  return {};
}

}  // namespace

void kill_point(const char* stage) {
  static const KillAt armed = parse_kill_at();
  if (armed.stage.empty() || armed.stage != stage) return;
  static std::atomic<unsigned long> reached{0};
  if (++reached == armed.count) ::raise(SIGKILL);
}

}  // namespace zsm
