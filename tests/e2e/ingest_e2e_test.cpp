// End-to-end: the real zsm-pipeline binary on small PATS-layout corpora written with HDF5.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <thread>

#include "storage/catalog.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/spawn_process.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

extern char** environ;

namespace zsm {
namespace {

namespace fs = std::filesystem;
using testing::binary_path;
using testing::run_command;
using testing::quote;

// intervals + segments in a canonical order, without row ids: what "same content" means.
std::string canonical_dump(const std::string& db) {
  const Catalog c = Catalog::open_read_only(db);
  std::ostringstream s;
  for (const auto& i : c.intervals())
    s << i.interval_id << ' ' << i.speaker << ' ' << i.split << ' ' << i.frames << ' ' << i.path << ' '
      << i.content_hash << ' ' << i.size_bytes << ' ' << i.mtime_ns << ' ' << i.has_bert << '\n';
  for (const auto& g : c.segments()) s << g.interval_id << ' ' << g.first_frame << ' ' << g.length << '\n';
  return s.str();
}

// The corpus of the bad-input list, next to good intervals.
void write_bad_corpus(const std::string& root) {
  testing::write_pats_corpus(root, {{"100", "oliver", "train", 100},
                                    {"101", "oliver", "dev", 90},
                                    {"cmu0000000001", "bee", "train", 80},
                                    {"cmu0000000002", "bee", "test", 80},
                                    {"nokey", "bee", "train", 80},
                                    {"nan", "bee", "train", 80},
                                    {"inf", "bee", "train", 80},
                                    {"truncated", "seth", "train", 80},
                                    {"noth5", "seth", "train", 80},
                                    {"mismatch", "seth", "train", 80},
                                    {"empty", "seth", "train", 80},
                                    {"norow_csv", "seth", "train", 80},
                                    {"unreadable", "seth", "train", 80},
                                    {"listed_missing", "seth", "train", 80}});
  const auto path = [&](const std::string& spk, const std::string& id) { return testing::pats_interval_path(root, spk, id); };
  auto bee = testing::make_pats_interval(80, 11);
  bee.text_bert.reset();  // many real bee files: catalogued, with a note
  write_pats_interval(path("bee", "cmu0000000002"), bee);
  auto nokey = testing::make_pats_interval(80, 12);
  nokey.pose_normalize.reset();
  write_pats_interval(path("bee", "nokey"), nokey);
  auto nan = testing::make_pats_interval(80, 13);
  nan.pose_data->at(3, 7) = std::numeric_limits<double>::quiet_NaN();
  write_pats_interval(path("bee", "nan"), nan);
  auto inf = testing::make_pats_interval(80, 14);
  inf.text_bert->at(1, 1) = std::numeric_limits<float>::infinity();
  write_pats_interval(path("bee", "inf"), inf);
  fs::resize_file(path("seth", "truncated"), fs::file_size(path("seth", "truncated")) / 2);
  std::ofstream(path("seth", "noth5"), std::ios::trunc) << "this was never HDF5\n";
  auto mismatch = testing::make_pats_interval(80, 15);
  mismatch.text_tokens->resize(60);
  write_pats_interval(path("seth", "mismatch"), mismatch);
  PatsInterval empty;
  empty.pose_data = Array2D<double>(0, kPatsPoseColumns);
  empty.pose_normalize = Array2D<double>(0, kPatsPoseColumns);
  empty.log_mel_400 = Array2D<float>(0, kLogMel400Bins);
  write_pats_interval(path("seth", "empty"), empty);
  fs::remove(path("seth", "norow_csv"));  // a CSV row with no file
  write_pats_interval(path("seth", "nocsv"), testing::make_pats_interval(80, 16));  // a file with no row
  // Unreadable even for root: a directory where the file should be.
  fs::remove(path("seth", "unreadable"));
  fs::create_directory(path("seth", "unreadable"));
  testing::write_missing_intervals(root, {"listed_missing"});
}

std::string path_of_nocsv(const std::string& root) { return testing::pats_interval_path(root, "seth", "nocsv"); }

TEST(IngestE2E, BadInputNeverStopsTheBatchAndEachFailureSaysWhy) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  write_bad_corpus(root);
  const auto db = (dir / "catalog.db").string();
  std::string out;
  const int rc = run_command(binary_path() + " ingest " + quote(root) + " --db " + quote(db) + " --jobs 2 --json", &out);
  EXPECT_EQ(rc, 1);
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ok"], false);  // as the exit status: failures
  EXPECT_EQ(j["intervals_ok"], 5);  // "mismatch" too: an optional key's length is a note (PATS' loader rule)
  EXPECT_EQ(j["intervals_skipped"], 1);
  EXPECT_EQ(j["speakers"], 3);  // seth: its only good interval is "mismatch"
  // Every bad file is a failure with its path, the step that failed and a reason. The reasons'
  // texts are checked where they are made (storage/: validation, probing, the corpus listing;
  // nodes/: the read node).
  std::set<std::string> failed;
  std::map<std::string, std::string> stage;
  for (const auto& f : j["failures"]) {
    failed.insert(f["interval_id"].get<std::string>());
    stage[f["interval_id"].get<std::string>()] = f["stage"].get<std::string>();
    EXPECT_FALSE(f["path"].get<std::string>().empty()) << f.dump();
    EXPECT_FALSE(f["reason"].get<std::string>().empty()) << f.dump();
  }
  EXPECT_EQ(stage["nokey"], "read_validate");   // the file is there, its key is not
  EXPECT_EQ(stage["nocsv"], "corpus_listing");  // a file the intervals CSV does not list
  const std::set<std::string> expected = {"nokey", "nan", "inf", "truncated", "noth5", "empty", "norow_csv", "nocsv", "unreadable"};
  EXPECT_EQ(j["intervals_failed"], expected.size());
  EXPECT_EQ(failed, expected);
  bool bert_note = false, length_note = false;
  for (const auto& n : j["notes"]) {
    bert_note |= n["interval_id"] == "cmu0000000002" && n["note"] == "missing key text/bert";
    length_note |= n["interval_id"] == "mismatch" &&
                   n["note"].get<std::string>().find("text/tokens has 60 rows but pose/data has 80 frames") != std::string::npos;
  }
  EXPECT_TRUE(bert_note);
  EXPECT_TRUE(length_note) << j["notes"].dump();
  // 100 frames: 4 segments at hop 10; 90: 3; 80: 2 each (mismatch's required keys cover all 80).
  EXPECT_EQ(j["segments"], 4 + 3 + 2 + 2 + 2);

  std::string stats;
  ASSERT_EQ(run_command(binary_path() + " catalog stats --db " + quote(db) + " --json", &stats), 0);
  const auto s = nlohmann::json::parse(stats);
  EXPECT_EQ(s["ok"], true);
  EXPECT_EQ(s["intervals"], 5);
  EXPECT_EQ(s["segments"], 13);
  EXPECT_EQ(s["failures"].size(), expected.size());
  EXPECT_EQ(s["corpus_root"], fs::absolute(root).lexically_normal().string());
  bool oliver_dev = false;
  for (const auto& g : s["groups"])
    if (g["speaker"] == "oliver" && g["split"] == "dev") {
      oliver_dev = true;
      EXPECT_EQ(g["intervals"], 1);
      EXPECT_EQ(g["segments"], 3);
      EXPECT_NEAR(g["seconds"].get<double>(), 6.0, 1e-9);
    }
  EXPECT_TRUE(oliver_dev);

  // -q leaves out the info lines, not the failures: an exit status of 1 comes with its reasons.
  std::string quiet;
  EXPECT_EQ(run_command(binary_path() + " -q ingest " + quote(root) + " --db " + quote(db), &quiet, true), 1);
  EXPECT_EQ(quiet.find("intervals ok"), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("warning: failed: corpus_listing: " + path_of_nocsv(root)), std::string::npos) << quiet;
}

TEST(IngestE2E, ExitStatusesAndHumanOutput) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  testing::write_pats_corpus(root, {{"1", "oliver", "train", 70}, {"2", "jon", "dev", 70}});
  const auto db = (dir / "c.db").string();
  std::string out;
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db " + quote(db), &out, true), 0);
  EXPECT_NE(out.find("2 intervals ok"), std::string::npos) << out;
  out.clear();
  // Unchanged on a rerun.
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db " + quote(db) + " --json", &out), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["intervals_unchanged"], 2);
  EXPECT_EQ(j["notes"].size(), 2u);  // text/w2v absent from both, reported again on a rerun
  EXPECT_EQ(j["intervals_ok"], 2);
  EXPECT_TRUE(j["failures"].empty());
  // The ids the other commands take, listed; a filter that matches nothing is a failure.
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " catalog intervals --db " + quote(db) + " --split dev --json", &out), 0) << out;
  const auto listed = nlohmann::json::parse(out);
  ASSERT_EQ(listed["intervals"].size(), 1u) << out;
  EXPECT_EQ(listed["ok"], true);
  EXPECT_EQ(listed["intervals"][0]["interval_id"], "2");
  EXPECT_EQ(listed["intervals"][0]["speaker"], "jon");
  EXPECT_EQ(listed["intervals"][0]["path"], "processed/jon/2.h5");
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " catalog intervals --db " + quote(db), &out), 0) << out;
  EXPECT_NE(out.find("oliver"), std::string::npos) << out;
  EXPECT_EQ(run_command(binary_path() + " catalog intervals --db " + quote(db) + " --speaker olivr", &out, true), 1) << out;
  EXPECT_NE(out.find("no interval of the speakers and splits given"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " catalog intervals --db " + quote(db) + " --speaker olivr --json", &out), 1) << out;
  EXPECT_NE(nlohmann::json::parse(out).value("error", "").find("no interval of the speakers and splits given"), std::string::npos) << out;

  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(dir.str()) + " --db " + quote(db), &out, true), 2);
  EXPECT_NE(out.find("ROOT has no cmu_intervals_df.csv: not a PATS folder"), std::string::npos) << out;
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db x --hop 0", &out, true), 2);  // bad hop
  EXPECT_NE(out.find("--hop: needs a whole number of at least 1, got \"0\""), std::string::npos) << out;
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db x --jobs 100000", &out, true), 2);  // a typo, not 100000 workers
  EXPECT_NE(out.find("--jobs: needs 0 (all cores) or a count of 1 to 1024"), std::string::npos) << out;
  // An empty value (an unset shell variable) is a usage error, in a command and in an option group,
  // not the filesystem's "Invalid argument []" after work has started.
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db ''", &out, true), 2);
  EXPECT_NE(out.find("--db: is given an empty value: give one, or leave the option out"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " style query --bank b.db --speaker ''", &out, true), 2);
  EXPECT_NE(out.find("--speaker: is given an empty value"), std::string::npos) << out;
  // A mistyped command is named, with the commands there are.
  EXPECT_EQ(run_command(binary_path() + " ingst " + quote(root), &out, true), 2);
  EXPECT_NE(out.find("\"ingst\" is no command (the commands: ingest, catalog"), std::string::npos) << out;
  EXPECT_EQ(run_command(binary_path() + " catalog stat --db x", &out, true), 2);
  EXPECT_NE(out.find("zsm-pipeline catalog: \"stat\" is no command"), std::string::npos) << out;
  out.clear();
  EXPECT_NE(run_command(binary_path() + " catalog stats --db " + quote((dir / "none.db").string()), &out, true), 0);
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
  // With --json a command that fails as a whole still prints one JSON object: the reason.
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " -q catalog stats --db " + quote((dir / "none.db").string()) + " --json", &out), 1);
  const auto failure = nlohmann::json::parse(out);
  EXPECT_EQ(failure["ok"], false);
  // A usage error too (exit 2), for a script that reads stdout.
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(root) + " --db x --hop 0 --json", &out), 2);
  EXPECT_EQ(nlohmann::json::parse(out)["ok"], false) << out;
  EXPECT_NE(failure["error"].get<std::string>().find("none.db: catalog does not exist"), std::string::npos) << out;
}

// A smaller file per interval (no BERT, no log_mel_512) so a corpus of many intervals stays small.
void write_kill_corpus(const std::string& root, int n) {
  std::vector<testing::CorpusInterval> rows;
  for (int i = 0; i < n; ++i) {
    std::string id = "k";
    id += std::to_string(1000 + i);
    rows.push_back({id, i % 3 == 0 ? "conan" : (i % 3 == 1 ? "fallon" : "maher"), "train", 64 + static_cast<std::size_t>(i % 40)});
  }
  testing::write_pats_corpus(root, rows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto iv = testing::make_pats_interval(rows[i].frames, static_cast<std::uint32_t>(i + 1));
    iv.text_bert.reset();
    iv.log_mel_512.reset();
    iv.pose_confidence.reset();
    write_pats_interval(testing::pats_interval_path(root, rows[i].speaker, rows[i].interval_id), iv);
  }
}

// A catalog holds one corpus: ingesting another one into it, while the first is still there, would
// replace its intervals under the same ids. Refused (exit 2), with --json too, the catalog as it was;
// a corpus that moved is taken over. A --db that cannot be a catalog is refused before a raw folder
// is converted.
TEST(IngestE2E, ACatalogOfAnotherCorpusIsRefusedAndAMovedCorpusTakenOver) {
  testing::TempDir dir;
  const auto first = (dir / "first").string(), second = (dir / "second").string();
  testing::write_pats_corpus(first, {{"1", "oliver", "train", 70}, {"2", "jon", "dev", 70}});
  testing::write_pats_corpus(second, {{"1", "ann", "train", 80}});
  const auto db = (dir / "c.db").string();
  std::string out;
  ASSERT_EQ(run_command(binary_path() + " -q ingest " + quote(first) + " --db " + quote(db), &out, true), 0) << out;
  const std::string before = canonical_dump(db);
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(second) + " --db " + quote(db) + " --json", &out), 2) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ok"], false);
  EXPECT_NE(j["error"].get<std::string>().find("--db " + db + ": is the catalog of the corpus " + first + " (2 intervals), which is still there"),
            std::string::npos)
      << out;
  EXPECT_EQ(canonical_dump(db), before);
  // Moved: the recorded corpus is gone, so the catalog follows it.
  fs::rename(first, dir / "moved");
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " -q ingest " + quote((dir / "moved").string()) + " --db " + quote(db), &out, true), 0) << out;
  EXPECT_EQ(Catalog::open_read_only(db).intervals().size(), 2u);

  // A raw folder with a --db that is a folder: refused before its PATS folder is written.
  const fs::path raw = dir / "raw";
  testing::add_signer_video(raw, "signer", "clip");
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(raw.string()) + " --db " + quote(dir.str()) + " --json", &out), 2) << out;
  EXPECT_NE(nlohmann::json::parse(out)["error"].get<std::string>().find("--db " + dir.str() + ": is a folder"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "raw_pats"));
  // So is one that is a catalog of another corpus (the moved one is still there).
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " ingest " + quote(raw.string()) + " --db " + quote(db), &out, true), 2) << out;
  EXPECT_NE(out.find("is the catalog of the corpus"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "raw_pats"));
}

TEST(IngestE2E, WorkerProcessesReadByDefaultInProcessOnRequestOrWithoutAWorkerProgram) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  write_bad_corpus(root);
  const auto workers_db = (dir / "workers.db").string(), threads_db = (dir / "threads.db").string(),
             fallback_db = (dir / "fallback.db").string();
  std::string out;
  EXPECT_EQ(run_command(binary_path() + " -q ingest " + quote(root) + " --db " + quote(workers_db) + " --json", &out), 1);
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["read_in"], "worker processes");
  const auto failed = j["intervals_failed"];
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " -q ingest " + quote(root) + " --db " + quote(threads_db) +
                            " --in-process --json", &out), 1);
  j = nlohmann::json::parse(out);
  EXPECT_EQ(j["read_in"], "this process");
  EXPECT_EQ(j["intervals_failed"], failed);
  // A worker program that is not there: a warning that says so, and the batch read in this process.
  // (That both ways write the same catalog is checked once, on the graph: ingest_graph_test.)
  const std::string missing = (dir / "no-worker-here").string();
  out.clear();
  EXPECT_EQ(run_command("ZSM_INGEST_WORKER=" + quote(missing) + " " + binary_path() + " ingest " + quote(root) +
                            " --db " + quote(fallback_db), &out, /*merge_stderr=*/true), 1);
  EXPECT_NE(out.find("ZSM_INGEST_WORKER=" + missing + " is not an executable file"), std::string::npos) << out;
  EXPECT_NE(out.find("reading the files in this process instead"), std::string::npos) << out;
  EXPECT_EQ(Catalog::open_read_only(fallback_db).failures().size(), failed.get<std::size_t>());
}

// State letter and parent of a process from /proc/PID/stat ("pid (comm) S ppid ..."); false when
// it is gone.
bool process_state(pid_t pid, char& state, pid_t& parent) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  const auto close = line.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos) return false;
  std::istringstream rest(line.substr(close + 1));
  return static_cast<bool>(rest >> state >> parent);
}

// The processes whose parent is `pid`.
std::vector<pid_t> child_pids(pid_t pid) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    char state = 0;
    pid_t parent = 0;
    if (process_state(static_cast<pid_t>(std::stol(name)), state, parent) && parent == pid)
      out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// Whether process `pid` has ended (gone, or a zombie waiting to be reaped) within `limit`.
bool ends_within(pid_t pid, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    char state = 0;
    pid_t parent = 0;
    if (!process_state(pid, state, parent) || state == 'Z' || state == 'X') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Killed by SIGKILL at three moments (core/kill_point.h: after the first batch is committed, with
// the 30th batch written but not committed, after the 60th is committed; one interval a batch),
// ingest leaves whole batches only, its worker processes end with it, and a rerun completes the
// catalog to what one uninterrupted run writes.
TEST(IngestE2E, SigkillAtThreeMomentsLeavesWholeBatchesAndARerunCompletesTheCatalog) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  constexpr int kIntervals = 90;
  write_kill_corpus(root, kIntervals);
  const auto reference = (dir / "reference.db").string();
  std::string out;
  ASSERT_EQ(run_command(binary_path() + " -q ingest " + quote(root) + " --db " + quote(reference), &out), 0);
  const auto expected = canonical_dump(reference);

  struct Moment {
    const char* kill_at;
    std::size_t intervals_left;  // in the catalog after the kill
  };
  for (const Moment m : {Moment{"catalog-batch-committed:1", 1}, Moment{"catalog-batch-written:30", 29},
                         Moment{"catalog-batch-committed:60", 60}}) {
    std::string name = m.kill_at;
    name[name.find(':')] = '_';
    const auto db = (dir / (name + ".db")).string();
    const std::string bin = binary_path();
    std::vector<std::string> args = {bin, "-q", "ingest", root, "--db", db, "--jobs", "1", "--batch-size", "1"};
    const pid_t pid = testing::spawn_process(args, {std::string("ZSM_TEST_KILL_AT=") + m.kill_at});
    // Its read/validate workers, seen while it runs (it ends by itself, at the kill point).
    std::vector<pid_t> workers;
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) != pid) {
      for (const pid_t w : child_pids(pid))
        if (std::find(workers.begin(), workers.end(), w) == workers.end()) workers.push_back(w);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << m.kill_at << ": ingest ended with status " << status;
    // Its worker processes notice that their socket closed and end by themselves.
    EXPECT_FALSE(workers.empty()) << m.kill_at << ": ingest was not seen to start a worker process";
    for (const pid_t w : workers) EXPECT_TRUE(ends_within(w, std::chrono::seconds(30))) << "worker " << w << " outlived ingest";
    // Whole batches only: the committed intervals, each with exactly its segments.
    {
      const Catalog c = Catalog::open_read_only(db);
      EXPECT_EQ(c.intervals().size(), m.intervals_left) << m.kill_at;
      std::map<std::string, std::size_t> per_interval;
      for (const auto& s : c.segments()) ++per_interval[s.interval_id];
      for (const auto& i : c.intervals())
        EXPECT_EQ(per_interval[i.interval_id], segment_starts(i.frames, kDefaultSegmentHop).size()) << i.interval_id;
    }
    std::string rerun;
    ASSERT_EQ(run_command(bin + " -q ingest " + quote(root) + " --db " + quote(db) + " --json", &rerun), 0);
    EXPECT_EQ(nlohmann::json::parse(rerun)["intervals_ok"], kIntervals) << m.kill_at;
    EXPECT_EQ(canonical_dump(db), expected) << "after a kill at " << m.kill_at;
  }
}

}  // namespace
}  // namespace zsm
