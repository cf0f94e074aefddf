#include "core/process_pool.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// The answer deadline of the timeout tests: long against the fake worker's answer even on a loaded
// machine (a replacement is started and answers a request under it), short enough for the tests.
constexpr std::chrono::milliseconds kReplyTimeout{3000};

// Polls `done` every 20 ms until it holds; false if it still does not after 60 s (a hang guard,
// not a time limit).
template <class Predicate>
bool eventually(Predicate done) {
  for (int i = 0; i < 3000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

ProcessPool::Options fake_workers(std::size_t n, std::vector<std::string> args = {}) {
  ProcessPool::Options o;
  o.program = ZSM_FAKE_WORKER;
  o.args = std::move(args);
  o.workers = n;
  o.hello = "fake hello";
  o.start_timeout = std::chrono::milliseconds(10'000);
  return o;
}

// Built with += rather than literal + string: GCC 12 reports a false -Wrestrict on the latter.
std::string joined(const char* head, const std::string& tail) {
  std::string s = head;
  s += tail;
  return s;
}
std::string request_name(int i) { return joined("r", std::to_string(i)); }
std::string echo(const std::string& request) { return joined("echo:", request); }

// Submits every request, waits for all replies; reply (or "error: ...") per request.
std::map<std::string, std::string> run_all(ProcessPool& pool, const std::vector<std::string>& requests) {
  std::mutex m;
  std::map<std::string, std::string> replies;
  for (const auto& r : requests)
    pool.submit(r, [&, r](ProcessPool::Reply reply) {
      std::lock_guard lock(m);
      replies[r] = reply.ok ? reply.payload : joined("error: ", reply.error);
    });
  pool.drain();
  return replies;
}

TEST(ProcessPool, EveryRequestGetsItsOwnReply) {
  ProcessPool pool(fake_workers(3));
  pool.wait_until_ready();
  std::vector<std::string> requests;
  for (int i = 0; i < 200; ++i) requests.push_back(request_name(i));
  const auto replies = run_all(pool, requests);
  ASSERT_EQ(replies.size(), requests.size());
  for (const auto& r : requests) EXPECT_EQ(replies.at(r), echo(r));
  EXPECT_EQ(pool.replacements(), 0u);
}

TEST(ProcessPool, AWorkerThatCrashesFailsOnlyItsRequestAndIsReplaced) {
  ProcessPool pool(fake_workers(2));
  pool.wait_until_ready();
  std::vector<std::string> requests{"crash", "exit"};
  for (int i = 0; i < 50; ++i) requests.push_back(request_name(i));
  const auto replies = run_all(pool, requests);
  EXPECT_NE(replies.at("crash").find("killed by signal 11"), std::string::npos) << replies.at("crash");
  EXPECT_NE(replies.at("crash").find("ended before answering"), std::string::npos) << replies.at("crash");
  EXPECT_NE(replies.at("exit").find("exited with status 3"), std::string::npos) << replies.at("exit");
  for (int i = 0; i < 50; ++i) EXPECT_EQ(replies.at(request_name(i)), echo(request_name(i)));
  // Each is blamed once a second worker has ended on it too.
  EXPECT_NE(replies.at("crash").find("as the one before it did"), std::string::npos) << replies.at("crash");
  EXPECT_EQ(pool.replacements(), 4u);
}

TEST(ProcessPool, AWorkerThatHangsIsStoppedAfterTheTimeout) {
  auto options = fake_workers(1);
  options.reply_timeout = kReplyTimeout;
  ProcessPool pool(options);
  pool.wait_until_ready();
  const auto replies = run_all(pool, {"hang", "after"});
  EXPECT_NE(replies.at("hang").find("gave no answer within 3 s"), std::string::npos) << replies.at("hang");
  EXPECT_EQ(replies.at("after"), "echo:after");  // sent again, to the replacement
}

TEST(ProcessPool, ABrokenAnswerOrAnAnswerToNothingReplacesTheWorker) {
  ProcessPool pool(fake_workers(1));
  pool.wait_until_ready();
  const auto garbage = run_all(pool, {"garbage"});
  EXPECT_NE(garbage.at("garbage").find("not our protocol"), std::string::npos) << garbage.at("garbage");
  const auto twice = run_all(pool, {"twice"});
  EXPECT_EQ(twice.at("twice"), "echo:twice");
  const auto later = run_all(pool, {"later"});  // the extra answer was not taken for this one
  EXPECT_EQ(later.at("later"), "echo:later");
  EXPECT_EQ(pool.replacements(), 3u);  // garbage on two workers in turn, then the double answer
}

TEST(ProcessPool, RequestsStartWithTheFirstWorkerReadyAndOnesThatNeverStartAreLeftOut) {
  testing::TempDir dir;
  auto options = fake_workers(3, {"--all-but-first-slow", (dir / "first").string()});
  options.start_timeout = std::chrono::milliseconds(1000);  // the two slow ones say hello after 30 s
  ProcessPool pool(options);
  pool.wait_until_ready();  // returns with the first: the others are still loading
  std::vector<std::string> requests;
  for (int i = 0; i < 20; ++i) requests.push_back(request_name(i));
  for (const auto& [r, reply] : run_all(pool, requests)) EXPECT_EQ(reply, echo(r));
  EXPECT_EQ(pool.ready_workers(), 1u);
  // Past their start deadline the slow two are stopped (logged) long before their 30 s are up: the
  // processes that left their pid are gone (killed and reaped), and the first goes on alone.
  std::vector<pid_t> slow;
  ASSERT_TRUE(eventually([&] {
    slow.clear();
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (const auto name = e.path().filename().string(); name.rfind("first.slow.", 0) == 0)
        slow.push_back(static_cast<pid_t>(std::stoi(name.substr(11))));
    return slow.size() == 2;
  })) << "the two slow workers never started";
  EXPECT_TRUE(eventually([&] {
    return std::all_of(slow.begin(), slow.end(), [](pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; });
  })) << "the workers that did not start in time were not stopped";
  EXPECT_EQ(pool.ready_workers(), 1u);
  requests.assign({"after1", "after2"});
  for (const auto& [r, reply] : run_all(pool, requests)) EXPECT_EQ(reply, echo(r));
  EXPECT_EQ(pool.replacements(), 0u);
}

TEST(ProcessPool, AWorkerThatDiesWhileIdleIsReplacedAndNoRequestIsLostOrBlamed) {
  ProcessPool pool(fake_workers(1));
  pool.wait_until_ready();
  const auto pid = std::stoi(run_all(pool, {"pid"}).at("pid"));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  // Submitted at once: the dispatcher may write to the dead worker before it sees it is gone.
  std::vector<std::string> requests{"a", "b", "c"};
  for (const auto& [r, reply] : run_all(pool, requests)) EXPECT_EQ(reply, echo(r));
  EXPECT_EQ(pool.replacements(), 1u);
  EXPECT_EQ(pool.ready_workers(), 1u);
}

TEST(ProcessPool, APartFrameThenSilenceIsATimeoutAndALateExtraAnswerIsCaught) {
  auto options = fake_workers(1);
  options.reply_timeout = kReplyTimeout;
  ProcessPool pool(options);
  pool.wait_until_ready();
  const auto partial = run_all(pool, {"partial", "after"});
  EXPECT_NE(partial.at("partial").find("gave no answer within 3 s"), std::string::npos) << partial.at("partial");
  EXPECT_EQ(partial.at("after"), "echo:after");
  EXPECT_EQ(pool.replacements(), 1u);
  // An answer that comes while the worker has nothing to answer is not kept for the next request.
  EXPECT_EQ(run_all(pool, {"late-extra"}).at("late-extra"), "echo:late-extra");
  EXPECT_TRUE(eventually([&] { return pool.replacements() >= 2; }));
  EXPECT_EQ(pool.replacements(), 2u);
  EXPECT_EQ(run_all(pool, {"next"}).at("next"), "echo:next");
}

TEST(ProcessPool, AProgramThatIsNotAWorkerIsRefusedAtStart) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--no-hello"}, {"other hello"}}) {
    ProcessPool pool(fake_workers(2, args));
    try {
      pool.wait_until_ready();
      FAIL() << "a worker without the expected hello was accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(ZSM_FAKE_WORKER), std::string::npos) << what;
      if (args[0] == "--no-hello")
        EXPECT_NE(what.find("ended before saying hello (it exited with status 4)"), std::string::npos) << what;
      else
        EXPECT_NE(what.find("greeted with \"other hello\" instead of \"fake hello\""), std::string::npos) << what;
    }
  }
  auto missing = fake_workers(1);
  missing.program = "/nonexistent/worker";
  EXPECT_THROW(ProcessPool pool(missing), Error);
}

TEST(ProcessPool, RequestsQueuedBeforeAFailedStartAreAnsweredWithAnError) {
  ProcessPool pool(fake_workers(1, {"--no-hello"}));
  bool answered = false;
  pool.submit("early", [&](ProcessPool::Reply reply) {
    answered = true;
    EXPECT_FALSE(reply.ok);
  });
  EXPECT_THROW(pool.wait_until_ready(), Error);
  pool.drain();
  EXPECT_TRUE(answered);
}

}  // namespace
}  // namespace zsm
