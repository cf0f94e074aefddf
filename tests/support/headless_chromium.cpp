#include "tests/support/headless_chromium.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<unsigned char> base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  out.reserve(text.size() / 4 * 3);
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw std::runtime_error("base64: unexpected character");
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
    }
  }
  return out;
}

void write_all(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("chromium: cannot write to its DevTools pipe (did it exit?)");
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

bool chromium_available() {
  std::string where;
  return run_command("command -v chromium", &where) == 0;
}

HeadlessChromium::HeadlessChromium(int width, int height, const std::string& profile_dir, double timeout_s) {
  int commands[2], replies[2];
  signal(SIGPIPE, SIG_IGN);  // a browser that exited makes write() fail, not kill the test
  if (pipe2(commands, O_CLOEXEC) != 0 || pipe2(replies, O_CLOEXEC) != 0) throw std::runtime_error("chromium: cannot make pipes");
  const std::string window = "--window-size=" + std::to_string(width) + "," + std::to_string(height);
  const std::string profile = "--user-data-dir=" + profile_dir;
  pid_ = fork();
  if (pid_ < 0) {
    for (int fd : {commands[0], commands[1], replies[0], replies[1]}) close(fd);
    throw std::runtime_error("chromium: cannot fork");
  }
  if (pid_ == 0) {
    setpgid(0, 0);  // its own process group: a browser that will not close is killed with its helpers
    // The browser reads commands on fd 3 and writes replies on fd 4; its own chatter (dbus,
    // GPU) goes nowhere. Both ends first above 4 so that neither dup2 overwrites the other
    // (dup2 clears close-on-exec on 3 and 4).
    const int in = fcntl(commands[0], F_DUPFD_CLOEXEC, 10), out = fcntl(replies[1], F_DUPFD_CLOEXEC, 10);
    dup2(in, 3);
    dup2(out, 4);
    const int null = open("/dev/null", O_RDWR);
    dup2(null, 0);
    dup2(null, 1);
    dup2(null, 2);
    execlp("chromium", "chromium", "--headless", "--remote-debugging-pipe", "--no-sandbox", "--disable-gpu",
           "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--mute-audio",
           "--hide-scrollbars", window.c_str(), profile.c_str(), "about:blank", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(commands[0]);
  close(replies[1]);
  to_browser_ = commands[1];
  from_browser_ = replies[0];
  try {
    attach(width, height, timeout_s);
  } catch (...) {
    shut_down();
    throw;
  }
}

void HeadlessChromium::attach(int width, int height, double timeout_s) {
  // The page chromium opened: attach to it (flat sessions: the page's commands carry sessionId).
  const double deadline = now_s() + timeout_s;
  std::string target;
  while (target.empty()) {
    const auto targets = call("Target.getTargets", nlohmann::json::object(), deadline - now_s(), false);
    for (const auto& t : targets["targetInfos"])
      if (t.value("type", "") == "page") target = t["targetId"];
    if (target.empty()) {
      if (now_s() > deadline) throw std::runtime_error("chromium: no page to attach to");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  session_ = call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}}, deadline - now_s(), false)["sessionId"];
  call("Emulation.setDeviceMetricsOverride", {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}},
       deadline - now_s());
}

HeadlessChromium::~HeadlessChromium() { shut_down(); }

void HeadlessChromium::shut_down() {
  if (pid_ > 0) {
    try {
      call("Browser.close", nlohmann::json::object(), 10, false);
    } catch (const std::exception&) {
    }
    int status = 0;
    bool reaped = false;
    for (int i = 0; i < 100 && !reaped; ++i) {
      reaped = waitpid(pid_, &status, WNOHANG) == pid_;
      if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!reaped) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  if (to_browser_ >= 0) close(to_browser_);
  if (from_browser_ >= 0) close(from_browser_);
  to_browser_ = from_browser_ = -1;
}

nlohmann::json HeadlessChromium::read_message(double deadline) {
  for (;;) {
    const auto end = buffer_.find('\0');
    if (end != std::string::npos) {
      const std::string text = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      return nlohmann::json::parse(text);
    }
    const double left = deadline - now_s();
    if (left <= 0) throw std::runtime_error("chromium: no reply in time");
    pollfd p{from_browser_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left * 1000) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // the deadline is checked above
    char chunk[65536];
    const ssize_t n = ::read(from_browser_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("chromium: its DevTools pipe closed (it exited)");
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

nlohmann::json HeadlessChromium::call(const std::string& method, const nlohmann::json& params, double timeout_s, bool on_page) {
  const int id = next_id_++;
  nlohmann::json message = {{"id", id}, {"method", method}, {"params", params}};
  if (on_page) message["sessionId"] = session_;
  write_all(to_browser_, message.dump() + std::string(1, '\0'));
  const double deadline = now_s() + timeout_s;
  for (;;) {
    nlohmann::json reply = read_message(deadline);
    if (!reply.contains("id")) {
      if (events_.size() < 10000) events_.push_back(std::move(reply));
      continue;
    }
    if (reply["id"] != id) continue;  // a reply to a command given up on
    if (reply.contains("error")) throw std::runtime_error("chromium: " + method + ": " + reply["error"].dump());
    return reply.value("result", nlohmann::json::object());
  }
}

void HeadlessChromium::wait_for_event(const std::string& method, double timeout_s) {
  const double deadline = now_s() + timeout_s;
  for (;;) {
    for (auto it = events_.begin(); it != events_.end(); ++it)
      if (it->value("method", "") == method && it->value("sessionId", "") == session_) {
        events_.erase(events_.begin(), it + 1);
        return;
      }
    events_.clear();
    nlohmann::json message = read_message(deadline);
    if (!message.contains("id")) events_.push_back(std::move(message));
  }
}

void HeadlessChromium::navigate(const std::string& url, double timeout_s) {
  call("Page.enable", nlohmann::json::object(), timeout_s);
  events_.clear();
  const auto r = call("Page.navigate", {{"url", url}}, timeout_s);
  if (r.contains("errorText")) throw std::runtime_error("chromium: cannot open " + url + ": " + r["errorText"].get<std::string>());
  wait_for_event("Page.loadEventFired", timeout_s);
}

nlohmann::json HeadlessChromium::evaluate(const std::string& expression, double timeout_s) {
  const auto r = call("Runtime.evaluate", {{"expression", expression}, {"awaitPromise", true}, {"returnByValue", true}}, timeout_s);
  if (r.contains("exceptionDetails")) throw std::runtime_error("chromium: script failed: " + r["exceptionDetails"].dump());
  return r["result"].value("value", nlohmann::json());
}

std::vector<unsigned char> HeadlessChromium::screenshot_png() {
  const auto r = call("Page.captureScreenshot", {{"format", "png"}}, 60);
  return base64_decode(r["data"].get<std::string>());
}

}  // namespace zsm::testing
