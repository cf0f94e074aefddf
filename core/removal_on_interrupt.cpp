#include "core/removal_on_interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

#include "core/error.h"

namespace zsm {
namespace {

constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
char g_path[4096];                    // the file to remove, written before the handlers go in
std::atomic<bool> g_guarding{false};  // a guard lives
std::array<struct sigaction, kSignals.size()> g_before{};

extern "C" void remove_and_die(int sig) {
  ::unlink(g_path);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

RemovalOnInterrupt::RemovalOnInterrupt(const std::string& path) {
  if (path.empty() || path.size() >= sizeof g_path) throw Error("cannot guard \"" + path + "\" against interrupts: empty or too long a path");
  if (g_guarding.exchange(true)) throw Error("a file is already guarded against interrupts in this process");
  std::memcpy(g_path, path.c_str(), path.size() + 1);
  struct sigaction action{};
  action.sa_handler = remove_and_die;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < kSignals.size(); ++i) {
    struct sigaction before{};
    ::sigaction(kSignals[i], nullptr, &before);
    g_before[i] = before;
    // A signal the caller ignores (nohup's SIGHUP) stays ignored.
    if (before.sa_handler != SIG_IGN) ::sigaction(kSignals[i], &action, nullptr);
  }
}

RemovalOnInterrupt::~RemovalOnInterrupt() {
  for (std::size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &g_before[i], nullptr);
  g_guarding = false;
}

}  // namespace zsm
