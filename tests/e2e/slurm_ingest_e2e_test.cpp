// Sharded ingest on real Slurm: a one-node cluster started here (munged as the munge user,
// slurmctld and slurmd as root, ports, state and spool of its own under a temporary folder, the
// node's CPUs and memory from this machine), scripts/slurm/submit-ingest.sh submitting the
// ingest array (N = 3) and the dependent merge, and the merged catalog compared with a
// single-process ingest of the same synthetic corpus; then scripts/slurm/submit-style-build.sh
// the same way (a style build array of N = 3 over that catalog with a tiny model, and its
// dependent `style merge`) against a whole `style build`. Every daemon started is stopped by its pid,
// also when the test fails. Skipped, saying so, where Slurm or munge is not installed
// (scripts/setup.sh installs them) or the test does not run as root (slurmd and munged need it).
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "storage/catalog.h"
#include "storage/style_bank.h"
#include "tests/support/catalog_content.h"
#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

extern char** environ;

namespace zsm {
namespace {

namespace fs = std::filesystem;
using testing::binary_path;
using testing::run_command;
using testing::quote;

// `name` on PATH or in the sbin folders (root's daemons), or empty.
std::string find_program(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin:/usr/local/sbin";
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  return {};
}

// A daemon run in the foreground as our child, its output in `log`. Stopped by its pid when the
// object goes: SIGTERM, up to 10 s to exit, then SIGKILL.
class Daemon {
 public:
  Daemon(const std::vector<std::string>& argv, const std::string& log) : name_(argv.front()) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon() { stop(); }
  bool started() const { return pid_ > 0; }
  // Whether it is still running (it has not exited by itself).
  bool alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
    return pid_ > 0;
  }
  void stop() {
    if (!alive()) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!alive()) return;
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  pid_t pid_ = -1;
};

// A TCP port nobody listens on now (the kernel's choice for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}

std::size_t memory_mb() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  while (meminfo >> key >> kb)
    if (key == "MemTotal:") return kb / 1024;
  return 1024;
}

// Every log of the cluster and of its jobs, for a failure's message.
std::string logs_under(const fs::path& dir) {
  std::string out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.is_regular_file() && (e.path().extension() == ".log" || e.path().extension() == ".out"))
      out += "--- " + e.path().string() + "\n" + testing::read_text(e.path()) + "\n";
  return out;
}

// A one-node Slurm cluster of its own. Its daemons stop (in reverse order) when it goes.
class SlurmCluster {
 public:
  explicit SlurmCluster(const fs::path& dir) : dir_(dir) {}
  ~SlurmCluster() {
    if (!conf_.empty()) run_command("SLURM_CONF=" + quote(conf_) + " scancel --quiet --user=root", nullptr, true);
    while (!daemons_.empty()) daemons_.pop_back();
    for (const char* suffix : {".socket", ".socket.lock", ".pid", ".seed", ".log"}) fs::remove(munge_base_ + suffix);
  }
  const std::string& conf() const { return conf_; }

  // Starts munged, slurmctld and slurmd; empty when all three run and the node is idle, else why not.
  std::string start() {
    const std::string name = "zsm" + std::to_string(::getpid());
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    fs::create_directories(dir_ / "log");
    // munged refuses a socket folder others can write to, and runs as munge: /run/munge as the
    // munge package makes it, our files named after this process.
    fs::create_directories("/run/munge");
    if (run_command("chown munge:munge /run/munge && chmod 0755 /run/munge", nullptr, true) != 0)
      return "cannot give /run/munge to the munge user";
    if (!fs::exists("/etc/munge/munge.key")) return "/etc/munge/munge.key is missing (the munge package makes it)";
    munge_base_ = "/run/munge/" + name;
    const std::string socket = munge_base_ + ".socket";
    daemons_.push_back(std::make_unique<Daemon>(
        std::vector<std::string>{find_program("setpriv"), "--reuid=munge", "--regid=munge", "--init-groups",
                                 find_program("munged"), "--foreground", "--socket=" + socket,
                                 "--pid-file=" + munge_base_ + ".pid", "--log-file=" + munge_base_ + ".log",
                                 "--seed-file=" + munge_base_ + ".seed"},
        (dir_ / "log" / "munged.out").string()));
    if (!wait_for([&] { return fs::exists(socket); }, 20)) return "munged did not create " + socket;

    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    std::string hostname = host;
    hostname = hostname.substr(0, hostname.find('.'));
    const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
    conf_ = (dir_ / "slurm.conf").string();
    std::ofstream(conf_) << "ClusterName=" << name << "\nSlurmctldHost=" << hostname << "(127.0.0.1)\n"
                         << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
                         << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
                         << "AuthInfo=socket=" << socket << "\n"
                         << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
                         << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
                         << "SlurmctldPidFile=" << (dir_ / "slurmctld.pid").string() << "\n"
                         << "SlurmdPidFile=" << (dir_ / "slurmd.pid").string() << "\n"
                         << "SlurmctldLogFile=" << (dir_ / "log" / "slurmctld.log").string() << "\n"
                         << "SlurmdLogFile=" << (dir_ / "log" / "slurmd.log").string() << "\n"
                         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                         << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
                         << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
                         << "JobCompType=jobcomp/none\nMpiDefault=none\nReturnToService=2\n"
                         << "SlurmdParameters=config_overrides\nDependencyParameters=kill_invalid_depend\n"
                         << "NodeName=" << name << " NodeAddr=127.0.0.1 NodeHostname=" << hostname << " CPUs=" << cpus
                         << " RealMemory=" << memory_mb() * 9 / 10 << " State=UNKNOWN\n"
                         << "PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
    daemons_.push_back(std::make_unique<Daemon>(std::vector<std::string>{find_program("slurmctld"), "-D", "-f", conf_},
                                                (dir_ / "log" / "slurmctld.out").string()));
    daemons_.push_back(std::make_unique<Daemon>(
        std::vector<std::string>{find_program("slurmd"), "-D", "-f", conf_, "-N", name},
        (dir_ / "log" / "slurmd.out").string()));
    for (auto& d : daemons_)
      if (!d->started()) return "could not start " + d->name();
    const bool idle = wait_for(
        [&] {
          std::string state;
          run_command("SLURM_CONF=" + quote(conf_) + " sinfo -h -o %T -n " + name, &state, true);
          return state.rfind("idle", 0) == 0;
        },
        60);
    for (auto& d : daemons_)
      if (!d->alive()) return d->name() + " exited";
    return idle ? "" : "the node did not become idle within 60 s";
  }

  // JobState of a job ("COMPLETED", "FAILED", ...), once it has one of the final states; empty
  // after `seconds` (a hang guard).
  std::string wait_until_done(const std::string& job, int seconds) {
    std::string state;
    wait_for(
        [&] {
          std::string out;
          run_command("SLURM_CONF=" + quote(conf_) + " scontrol -o show job " + job, &out, true);
          const auto at = out.find("JobState=");
          state = at == std::string::npos ? "" : out.substr(at + 9, out.find(' ', at) - at - 9);
          return state == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT" ||
                 state == "NODE_FAIL" || state == "OUT_OF_MEMORY" || state == "BOOT_FAIL" || state == "DEADLINE";
        },
        seconds);
    return state;
  }

 private:
  template <typename F>
  static bool wait_for(F&& done, int seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    return done();
  }
  fs::path dir_;
  std::string conf_, munge_base_;
  std::vector<std::unique_ptr<Daemon>> daemons_;
};

TEST(SlurmIngestE2E, ArraysOfThreeShardsAndTheirDependentMergesEqualSingleRuns) {
  for (const char* program : {"slurmctld", "slurmd", "munged", "sbatch", "scontrol", "sinfo", "setpriv"})
    if (find_program(program).empty())
      GTEST_SKIP() << program << " is not installed: Slurm's test needs slurmctld, slurmd, slurm-client and munge "
                                 "(scripts/setup.sh installs them)";
  if (::geteuid() != 0) GTEST_SKIP() << "not root: slurmd and munged of the test's own cluster must start as root";

  testing::TempDir dir("zsm_slurm");
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  // The synthetic corpus, one interval damaged: its failure must come through the shards too (a
  // shard with a failed interval is a complete shard; its task succeeds).
  const auto corpus = (dir / "corpus").string();
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + quote(corpus) +
                            " --speakers 3 --unseen 0 --minutes-per-speaker 0.2 --seed 5",
                        nullptr),
            0);
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(corpus) / "processed"))
    if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 6u);
  fs::resize_file(files[1], fs::file_size(files[1]) / 3);
  const auto single = (dir / "single.db").string();
  ASSERT_EQ(run_command(binary_path() + " -q ingest " + quote(corpus) + " --db " + quote(single) + " --jobs 1", nullptr), 1);

  SlurmCluster cluster(dir / "cluster");
  const std::string why_not = cluster.start();
  ASSERT_EQ(why_not, "") << logs_under(dir / "cluster");

  const auto merged = (dir / "out" / "catalog.db").string();
  std::string ids;
  ASSERT_EQ(run_command("SLURM_CONF=" + quote(cluster.conf()) + " bash " +
                            quote(testing::source_dir() + "/scripts/slurm/submit-ingest.sh") + " --corpus " +
                            quote(corpus) + " --catalog " + quote(merged) + " --shards 3 --pipeline " +
                            quote(binary_path()),
                        &ids),
            0);
  std::istringstream job_ids(ids);
  std::string array_job, merge_job;
  job_ids >> array_job >> merge_job;
  ASSERT_FALSE(merge_job.empty()) << ids;
  const std::string state = cluster.wait_until_done(merge_job, 300);
  ASSERT_EQ(state, "COMPLETED") << "merge job " << merge_job << "\n" << logs_under(dir.path());

  const fs::path work = dir / "out" / "catalog.shards";
  for (int i = 0; i < 3; ++i) {
    const Catalog shard = Catalog::open_read_only((work / ("shard-" + std::to_string(i) + ".db")).string());
    EXPECT_EQ(shard.ingest_record()->shard, std::to_string(i) + "/3");
    EXPECT_LT(shard.intervals().size(), Catalog::open_read_only(single).intervals().size());
  }
  EXPECT_EQ(Catalog::open_read_only(single).failures().size(), 1u);
  EXPECT_EQ(testing::catalog_content(merged), testing::catalog_content(single));

  // The style bank of the merged catalog, sharded the same way, against a whole build.
  const auto config = (dir / "tiny.json").string(), model = (dir / "tiny.zsm").string();
  testing::write_small_model_config(config, 32, 32);
  ASSERT_EQ(run_command(binary_path() + " -q train --db " + quote(merged) + " --config " + quote(config) + " --out " + quote(model) +
                            " --epochs 1 --threads 1",
                        nullptr),
            0);
  const auto whole = (dir / "whole.bank").string();
  ASSERT_EQ(run_command(binary_path() + " -q style build --db " + quote(merged) + " --model " + quote(model) + " --bank " +
                            quote(whole) + " --threads 1",
                        nullptr),
            0);
  const auto bank = (dir / "out" / "styles.bank").string();
  std::string style_job_ids;
  ASSERT_EQ(run_command("SLURM_CONF=" + quote(cluster.conf()) + " bash " +
                            quote(testing::source_dir() + "/scripts/slurm/submit-style-build.sh") + " --catalog " +
                            quote(merged) + " --model " + quote(model) + " --bank " + quote(bank) + " --shards 3 --pipeline " +
                            quote(binary_path()),
                        &style_job_ids),
            0);
  std::istringstream style_ids(style_job_ids);
  style_ids >> array_job >> merge_job;
  ASSERT_FALSE(merge_job.empty()) << ids;
  ASSERT_EQ(cluster.wait_until_done(merge_job, 300), "COMPLETED") << "style merge job " << merge_job << "\n" << logs_under(dir.path());
  for (int i = 0; i < 3; ++i) {
    const auto shard = dir / "out" / "styles.shards" / ("shard-" + std::to_string(i) + ".bank");
    ASSERT_TRUE(fs::exists(shard)) << shard << "\n" << logs_under(dir.path());
    const auto record = StyleBank::open_read_only(shard.string()).build_record();
    ASSERT_TRUE(record.has_value());
    EXPECT_EQ(record->shard, std::to_string(i) + "/3");
    EXPECT_TRUE(record->complete);
  }
  const StyleBank a = StyleBank::open_read_only(bank), b = StyleBank::open_read_only(whole);
  EXPECT_FALSE(a.build_record().has_value());
  EXPECT_EQ(a.vector_count(), b.vector_count());
  const auto sa = a.speakers(), sb = b.speakers();
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].speaker, sb[i].speaker);
    EXPECT_EQ(sa[i].segments, sb[i].segments);
    ASSERT_EQ(sa[i].mean.size(), sb[i].mean.size());
    for (std::size_t k = 0; k < sa[i].mean.size(); ++k) EXPECT_NEAR(sa[i].mean[k], sb[i].mean[k], 1e-5) << sa[i].speaker;
  }
}

}  // namespace
}  // namespace zsm
