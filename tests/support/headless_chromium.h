#pragma once
// Debian's headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe:
// commands go to its fd 3, replies and events come from its fd 4, each one JSON text ended by a
// NUL), for tests that need what a page shows and not only its DOM: open a URL, run a script and
// wait for its promise (a page's own readiness, element rectangles), take a PNG of the viewport.
// Every wait has a deadline; nothing depends on virtual time.
#include <sys/types.h>

#include <deque>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zsm::testing {

// True when `chromium` is on the PATH.
bool chromium_available();

class HeadlessChromium {
 public:
  // Starts chromium with a fresh profile in `profile_dir` and one page whose viewport is
  // width x height CSS pixels at one device pixel per CSS pixel. Throws std::runtime_error when
  // it cannot start or does not answer within `timeout_s`.
  HeadlessChromium(int width, int height, const std::string& profile_dir, double timeout_s = 60);
  ~HeadlessChromium();  // Browser.close, then SIGKILL if it lingers (10 s); always reaped
  HeadlessChromium(const HeadlessChromium&) = delete;
  HeadlessChromium& operator=(const HeadlessChromium&) = delete;

  // Page.navigate; returns after the page's load event (its scripts have run; media may still be
  // loading: wait for what you need with evaluate()). Throws when it does not load in time.
  void navigate(const std::string& url, double timeout_s = 60);
  // Runtime.evaluate of `expression` in the page, awaiting the promise it returns, by value.
  // Throws std::runtime_error on a script exception or when `timeout_s` passes.
  nlohmann::json evaluate(const std::string& expression, double timeout_s);
  // The viewport as PNG bytes.
  std::vector<unsigned char> screenshot_png();

  // One DevTools command on the page's session; its "result". Throws on an "error" reply.
  nlohmann::json call(const std::string& method, const nlohmann::json& params, double timeout_s, bool on_page = true);

 private:
  void attach(int width, int height, double timeout_s);  // to the page chromium opened
  void shut_down();  // Browser.close, else SIGKILL to its process group; reaped
  nlohmann::json read_message(double deadline);
  // Returns once the page's session has sent `method` (an event kept while waiting for a reply
  // counts); throws when it has not in time.
  void wait_for_event(const std::string& method, double timeout_s);

  pid_t pid_ = -1;
  int to_browser_ = -1, from_browser_ = -1;
  int next_id_ = 1;
  std::string session_;
  std::string buffer_;
  std::deque<nlohmann::json> events_;  // events read while waiting for a reply, oldest first
};

}  // namespace zsm::testing
