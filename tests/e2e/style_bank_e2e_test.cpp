// The style bank end to end, with the real binary: synth-corpus -> ingest -> train a tiny model ->
// `style build`, `style add` (zero-shot, from the corpus folder), list, show, query, export, map,
// remove; reruns; readers while a writer adds; a sharded build and its merge; and the errors a user
// can cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "media/npy.h"
#include "storage/style_bank.h"
#include "storage/intervals_csv.h"
#include "tests/support/small_model_config.h"
#include "tests/support/spawn_process.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// stdout of `zsm-pipeline ARGS` and its exit status; stderr apart in `log`.
int zsm(const std::string& args, std::string* out, std::string* log = nullptr) {
  out->clear();
  const fs::path err = fs::temp_directory_path() / ("zsm_style_e2e_stderr_" + std::to_string(::getpid()));
  const int rc = run_command(binary_path() + " " + args + " 2>" + err.string(), out);
  if (log) *log = read_text(err);
  return rc;
}

json zsm_json(const std::string& args, int expected_rc = 0) {
  std::string out, log;
  const int rc = zsm(args + " --json", &out, &log);
  EXPECT_EQ(rc, expected_rc) << args << "\n" << log;
  const auto j = json::parse(out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << args << ": not JSON on stdout: " << out << "\n" << log;
  // Every command's object says "ok", as its exit status.
  EXPECT_EQ(j.value("ok", json()), json(rc == 0)) << args << ": " << out;
  return j;
}

// (speaker, interval_id, first_frame) -> row of vectors.npy, from an export's vectors.csv.
struct Exported {
  Array2D<float> values;
  std::map<std::tuple<std::string, std::string, std::size_t>, std::size_t> row_of;
  std::vector<std::vector<std::string>> rows;  // CSV fields, header left out
};

Exported read_export(const fs::path& dir) {
  Exported e;
  e.values = read_npy_float32((dir / "vectors.npy").string());
  std::ifstream in(dir / "vectors.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "vector_id,speaker,condition,interval_id,first_frame,split");
  while (std::getline(in, line)) {
    auto f = split_csv_line(line);
    EXPECT_EQ(f.size(), 6u) << line;
    if (f.size() != 6) continue;
    e.row_of[{f[1], f[3], std::stoul(f[4])}] = e.rows.size();
    e.rows.push_back(std::move(f));
  }
  return e;
}

class StyleBankE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_style_e2e");
    std::string out;
    const std::string bin = binary_path();
    ASSERT_EQ(run_command(bin + " -q synth-corpus --out " + corpus() +
                              " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 4 --no-audio-files --threads 2",
                          &out, true),
              0)
        << out;
    ASSERT_EQ(run_command(bin + " -q ingest " + corpus() + " --db " + db(), &out, true), 0) << out;
    const std::string tiny = (dir_->path() / "tiny.json").string();
    write_small_model_config(tiny, 32, 32);
    for (const auto& [name, seed] : {std::pair{"model", 3}, std::pair{"other", 5}})
      ASSERT_EQ(run_command(bin + " -q train --db " + db() + " --threads 1 --config " + tiny + " --out " + (dir_->path() / name).string() +
                                ".zsm --epochs 1 --seed " + std::to_string(seed),
                            &out, true),
                0)
          << out;
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string corpus() { return (dir_->path() / "corpus").string(); }
  static std::string db() { return (dir_->path() / "catalog.db").string(); }
  static std::string model() { return (dir_->path() / "model.zsm").string(); }
  static std::string other_model() { return (dir_->path() / "other.zsm").string(); }
  static std::string path(const std::string& name) { return (dir_->path() / name).string(); }
  static std::string build_args(const std::string& bank) {
    return "style build --db " + db() + " --model " + model() + " --bank " + bank + " --threads 1";
  }
  static TempDir* dir_;
};
TempDir* StyleBankE2e::dir_ = nullptr;

// The issue's check: a speaker enrolled zero-shot from its folder gets the style `style build`
// gives for the same data and checkpoint, segment by segment and in its mean.
TEST_F(StyleBankE2e, ZeroShotEnrolmentFromTheFolderEqualsStyleBuild) {
  const std::string built = path("zs_built.db"), added = path("zs_added.db");
  const json b = zsm_json(build_args(built));
  EXPECT_TRUE(b["ok"].get<bool>()) << b.dump();
  const json a = zsm_json("style add --bank " + added + " --model " + model() + " --speaker syn_ivory --from " + corpus() + " --threads 1");
  EXPECT_EQ(a["condition"], "unseen");  // the checkpoint did not train on syn_ivory
  const json seen = zsm_json("style add --bank " + added + " --model " + model() + " --speaker syn_fiery --from " + corpus() + " --threads 1");
  EXPECT_EQ(seen["condition"], "seen");

  std::string out;
  ASSERT_EQ(zsm("style export --bank " + built + " --out " + path("zs_built"), &out), 0);
  ASSERT_EQ(zsm("style export --bank " + added + " --out " + path("zs_added"), &out), 0);
  const Exported eb = read_export(path("zs_built")), ea = read_export(path("zs_added"));
  std::size_t compared = 0;
  for (const std::string speaker : {"syn_ivory", "syn_fiery"}) {
    std::size_t in_build = 0;
    for (const auto& [key, row] : eb.row_of) {
      if (std::get<0>(key) != speaker) continue;
      ++in_build;
      const auto it = ea.row_of.find(key);
      ASSERT_NE(it, ea.row_of.end()) << speaker << " " << std::get<1>(key) << ":" << std::get<2>(key) << " not enrolled";
      for (std::size_t c = 0; c < eb.values.cols; ++c)
        ASSERT_NEAR(eb.values.at(row, c), ea.values.at(it->second, c), 1e-4) << speaker << " column " << c;
      ++compared;
    }
    EXPECT_GT(in_build, 10u) << speaker;
  }
  EXPECT_EQ(compared, ea.rows.size());  // and nothing more was enrolled
  // The stored mean style too.
  const json sb = zsm_json("style show syn_ivory --bank " + built), sa = zsm_json("style show syn_ivory --bank " + added);
  EXPECT_EQ(sb["segments"], sa["segments"]);
  ASSERT_EQ(sb["mean"].size(), sa["mean"].size());
  for (std::size_t c = 0; c < sb["mean"].size(); ++c) EXPECT_NEAR(sb["mean"][c].get<double>(), sa["mean"][c].get<double>(), 1e-4);
  // Not trivially equal: two speakers' styles differ by far more than the tolerance.
  const json& i = sb;
  const json f = zsm_json("style show syn_fiery --bank " + built);
  double diff = 0;
  for (std::size_t c = 0; c < i["mean"].size(); ++c) diff = std::max(diff, std::abs(i["mean"][c].get<double>() - f["mean"][c].get<double>()));
  EXPECT_GT(diff, 1e-2);

  // `style build` leaves a speaker enrolled from a folder as it is: named, it is a failure that
  // says what to do; in a build of every speaker, it is skipped.
  std::string log;
  const json before = zsm_json("style list --bank " + added);
  EXPECT_EQ(zsm(build_args(added) + " --speakers syn_ivory", &out, &log), 1) << log;
  EXPECT_NE(log.find("syn_ivory is in the bank from `style add`"), std::string::npos) << log;
  EXPECT_EQ(zsm_json("style list --bank " + added), before);
  const json all = zsm_json(build_args(added));
  EXPECT_NE(std::find(all["skipped"].begin(), all["skipped"].end(), "syn_ivory"), all["skipped"].end()) << all.dump();
  EXPECT_EQ(zsm_json("style show syn_ivory --bank " + added)["origin"], sa["origin"]);
}

// A partial build (one speaker, as a killed build leaves whole speakers) is completed by a rerun,
// which skips what is there; a third run writes nothing.
TEST_F(StyleBankE2e, BuildIsRerunnableAndCompletesAPartialBank) {
  const std::string bank = path("rerun.db");
  json r = zsm_json(build_args(bank) + " --speakers syn_fiery");
  ASSERT_EQ(r["speakers"].size(), 1u);
  const std::size_t fiery = r["vectors_written"];
  r = zsm_json(build_args(bank));
  EXPECT_EQ(r["skipped"], json::array({"syn_fiery"}));
  EXPECT_EQ(r["speakers"].size(), 2u);
  const std::size_t rest = r["vectors_written"];
  r = zsm_json(build_args(bank));
  EXPECT_EQ(r["vectors_written"], 0u);
  EXPECT_EQ(r["skipped"].size(), 3u);
  const json list = zsm_json("style list --bank " + bank);
  EXPECT_EQ(list["vectors"].get<std::size_t>(), fiery + rest);
  // The same bank as one straight build.
  const json straight = zsm_json(build_args(path("straight.db")));
  EXPECT_EQ(straight["vectors_written"].get<std::size_t>(), fiery + rest);
  // --split: only that split's segments.
  const json train_only = zsm_json(build_args(path("train_only.db")) + " --split train");
  EXPECT_LT(train_only["vectors_written"].get<std::size_t>(), fiery + rest);
  EXPECT_GT(train_only["vectors_written"].get<std::size_t>(), 0u);
  // Over a bank of every split, another selection rebuilds its speakers, and says so.
  r = zsm_json(build_args(bank) + " --split train");
  ASSERT_EQ(r["replaced"].size(), 3u) << r.dump();
  EXPECT_NE(r["replaced"][0].get<std::string>().find(" catalog segments, rebuilt from this selection's "), std::string::npos)
      << r.dump();
  EXPECT_EQ(r["vectors_written"], train_only["vectors_written"]);
}

TEST_F(StyleBankE2e, ListShowQueryExportMapRemove) {
  const std::string bank = path("cmds.db");
  zsm_json(build_args(bank));
  EXPECT_TRUE(std::filesystem::exists(bank + ".matrix"));  // the rows file segment queries map
  const json list = zsm_json("style list --bank " + bank + " --model " + model());
  ASSERT_EQ(list["speakers"].size(), 3u);
  std::map<std::string, std::string> condition;
  for (const auto& s : list["speakers"]) condition[s["speaker"]] = s["condition"];
  EXPECT_EQ(condition["syn_ivory"], "unseen");
  EXPECT_EQ(condition["syn_fiery"], "seen");
  EXPECT_EQ(condition["syn_upbeat"], "seen");
  const std::size_t dim = list["style_dim"], vectors = list["vectors"];

  // Speakers nearest to a speaker: the others, best first, the query left out.
  const json q = zsm_json("style query --bank " + bank + " --speaker syn_ivory --k 5");
  ASSERT_EQ(q["matches"].size(), 2u);
  EXPECT_NE(q["matches"][0]["speaker"], "syn_ivory");
  EXPECT_GE(q["matches"][0]["score"].get<double>(), q["matches"][1]["score"].get<double>());
  const json show = zsm_json("style show syn_ivory --bank " + bank);
  EXPECT_EQ(show["mean"].size(), dim);
  EXPECT_EQ(show["nearest"][0]["speaker"], q["matches"][0]["speaker"]);
  // Only one condition's speakers: the seen speakers nearest an unseen one, say; segments too.
  const json seen_only = zsm_json("style query --bank " + bank + " --speaker syn_fiery --k 5 --condition seen");
  ASSERT_EQ(seen_only["matches"].size(), 1u);
  EXPECT_EQ(seen_only["matches"][0]["speaker"], "syn_upbeat");
  const json unseen_segments = zsm_json("style query --bank " + bank + " --speaker syn_fiery --segments --k 4 --condition unseen");
  ASSERT_EQ(unseen_segments["matches"].size(), 4u);
  for (const auto& m : unseen_segments["matches"]) EXPECT_EQ(m["speaker"], "syn_ivory");

  // Export, then query by one exported vector: that vector itself is the best match, score 1.
  std::string out;
  ASSERT_EQ(zsm("style export --bank " + bank + " --out " + path("cmds_export"), &out), 0);
  const Exported e = read_export(path("cmds_export"));
  ASSERT_EQ(e.values.rows, vectors);
  ASSERT_EQ(e.values.cols, dim);
  ASSERT_EQ(e.rows.size(), vectors);
  const std::size_t pick = vectors / 2;
  Array2D<float> one(1, dim);
  std::copy(e.values.row(pick), e.values.row(pick) + dim, one.row(0));
  write_npy_float32(path("one.npy"), one);
  const json byvec = zsm_json("style query --bank " + bank + " --vector " + path("one.npy") + " --segments --k 3");
  ASSERT_EQ(byvec["matches"].size(), 3u);
  EXPECT_EQ(byvec["matches"][0]["vector_id"].get<std::int64_t>(), std::stoll(e.rows[pick][0]));
  EXPECT_NEAR(byvec["matches"][0]["score"].get<double>(), 1.0, 1e-5);
  // By segment (interval:frame): the same segment is left out, its neighbours come back.
  const std::string seg = e.rows[pick][3] + ":" + e.rows[pick][4];
  const json byseg = zsm_json("style query --bank " + bank + " --segment " + seg + " --segments --k 3");
  ASSERT_EQ(byseg["matches"].size(), 3u);
  EXPECT_EQ(byseg["query"]["kind"], "segment");
  for (const auto& m : byseg["matches"]) EXPECT_NE(m["vector_id"].get<std::int64_t>(), std::stoll(e.rows[pick][0]));
  EXPECT_EQ(byseg["matches"][0]["vector_id"], byvec["matches"][1]["vector_id"]);
  // By vector id, bare or as styles name it (#42): the same query.
  for (const std::string& id : {e.rows[pick][0], "'#" + e.rows[pick][0] + "'"})  // quoted: # starts a shell comment
    EXPECT_EQ(zsm_json("style query --bank " + bank + " --segment " + id + " --segments --k 3")["matches"], byseg["matches"]) << id;

  // The map: a PNG with the PCA of every vector.
  const json map = zsm_json("style map --bank " + bank + " --out " + path("map.png"));
  EXPECT_EQ(map["points"].get<std::size_t>(), vectors);
  EXPECT_EQ(map["unseen_speakers"], 1);
  EXPECT_EQ(read_text(path("map.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  // Text output too (what people read).
  ASSERT_EQ(zsm("style list --bank " + bank, &out), 0);
  EXPECT_NE(out.find("syn_ivory"), std::string::npos);
  EXPECT_NE(out.find("unseen"), std::string::npos);

  const json removed = zsm_json("style remove syn_upbeat --bank " + bank);
  EXPECT_EQ(removed["speakers_left"], 2);
  EXPECT_EQ(zsm_json("style list --bank " + bank)["speakers"].size(), 2u);
  // Segment queries after the removal: none of its vectors, every other one.
  const std::size_t left = vectors - removed["vectors"].get<std::size_t>();
  const json all = zsm_json("style query --bank " + bank + " --speaker syn_ivory --segments --k " + std::to_string(vectors));
  std::size_t ivory = 0;
  for (const auto& m : all["matches"]) {
    EXPECT_NE(m["speaker"], "syn_upbeat");
    ivory += m["speaker"] == "syn_ivory";
  }
  EXPECT_EQ(all["matches"].size(), left);  // the query's own speaker's vectors rank too
  EXPECT_GT(ivory, 0u);
}

// Killed by SIGKILL once its first speaker is committed (core/kill_point.h; one speaker a
// transaction here), `style build` leaves that whole speaker only, and a rerun completes the bank
// to what one straight build writes.
// A bank and a catalog shared read-only (a lab's corpus folder, a read-only mount): both are WAL
// databases, whose readers need an -shm index that cannot be created there. They are read all the
// same, and nothing is written into the folder. As root (who may write anywhere) the commands run
// as nobody.
TEST_F(StyleBankE2e, ABankAndACatalogInAReadOnlyFolderAreRead) {
  const fs::path ro = path("read_only");
  const std::string bank = path("shared.db");
  zsm_json(build_args(bank));
  fs::create_directories(ro);
  fs::copy_file(bank, ro / "bank.db");
  fs::copy_file(db(), ro / "catalog.db");
  // What the copies hold is all there is: the logs, when readers left them, are empty.
  for (const std::string& f : {bank, db()}) ASSERT_TRUE(!fs::exists(f + "-wal") || fs::file_size(f + "-wal") == 0) << f;
  std::string as;
  if (::geteuid() == 0) {
    std::string out;
    if (run_command("setpriv --version", &out, true) != 0) GTEST_SKIP() << "running as root without setpriv: root reads any folder";
    as = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    for (fs::path p = ro; p != p.parent_path(); p = p.parent_path())  // nobody must reach the folder
      fs::permissions(p, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
  }
  for (const char* f : {"bank.db", "catalog.db"}) fs::permissions(ro / f, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  std::string out;
  const int listed = run_command(as + binary_path() + " style list --bank " + (ro / "bank.db").string(), &out, true);
  const int stats = run_command(as + binary_path() + " catalog stats --db " + (ro / "catalog.db").string(), &out, true);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(ro)) files.push_back(e.path().filename().string());
  fs::permissions(ro, fs::perms::owner_all, fs::perm_options::add);  // for the temporary folder's removal
  EXPECT_EQ(listed, 0) << out;
  EXPECT_EQ(stats, 0) << out;
  EXPECT_NE(out.find("syn_ivory"), std::string::npos) << out;
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"bank.db", "catalog.db"}));
}

TEST_F(StyleBankE2e, BuildKilledMidwayLeavesWholeSpeakersAndARerunCompletesIt) {
  const std::string bank = path("killed.db");
  const std::string bin = binary_path();
  std::vector<std::string> args = {bin, "-q", "style", "build", "--db", db(), "--model", model(), "--bank", bank,
                                   "--threads", "1", "--batch", "1", "--jobs", "1", "--vectors-per-transaction", "1"};
  const pid_t pid = testing::spawn_process(args, {"ZSM_TEST_KILL_AT=style-bank-speakers-committed:1"});
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "style build ended with status " << status;
  const std::size_t left = StyleBank::open_read_only(bank).speakers().size();
  EXPECT_EQ(left, 1u);
  // What was written is whole: every speaker's vector count is its segment count.
  for (const auto& s : StyleBank::open_read_only(bank).speakers())
    EXPECT_EQ(StyleBank::open_read_only(bank).vectors(s.speaker).size(), s.segments) << s.speaker;

  const json rerun = zsm_json(build_args(bank));
  EXPECT_EQ(rerun["skipped"].size(), left);
  zsm_json(build_args(path("straight_for_kill.db")));
  const json a = zsm_json("style list --bank " + bank), b = zsm_json("style list --bank " + path("straight_for_kill.db"));
  EXPECT_EQ(a["vectors"], b["vectors"]);
  ASSERT_EQ(a["speakers"].size(), b["speakers"].size());
  for (std::size_t i = 0; i < a["speakers"].size(); ++i) {
    EXPECT_EQ(a["speakers"][i]["speaker"], b["speakers"][i]["speaker"]);
    EXPECT_EQ(a["speakers"][i]["segments"], b["speakers"][i]["segments"]);
    EXPECT_NEAR(a["speakers"][i]["spread"].get<double>(), b["speakers"][i]["spread"].get<double>(), 1e-6);
  }
  // The rows file matches the completed bank (a segment query maps it).
  EXPECT_TRUE(std::filesystem::exists(bank + ".matrix"));
}

// `style build --shard I/N` three times and `style merge`: the bank a whole build writes (the same
// speakers, counts, vectors and means; vectors to float rounding, as the shards batch other
// segments together through the encoder). A killed shard is refused by the merge until its rerun
// completes it; other writers and a whole build leave a shard's bank alone.
TEST_F(StyleBankE2e, ShardedBuildMergedEqualsAWholeBuild) {
  const std::string whole = path("whole_for_shards.db");
  zsm_json(build_args(whole));
  const std::string bin = binary_path();
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) shards.push_back(path("style_shard_" + std::to_string(i) + ".bank"));
  // Shard 1 is killed after its first speaker is committed.
  const pid_t pid = testing::spawn_process({bin, "-q", "style", "build", "--db", db(), "--model", model(), "--bank", shards[1], "--threads",
                                            "1", "--batch", "1", "--vectors-per-transaction", "1", "--shard", "1/3"},
                                           {"ZSM_TEST_KILL_AT=style-bank-speakers-committed:1"});
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "style build ended with status " << status;
  std::size_t vectors = 0;
  for (int i : {0, 2}) {
    const json r = zsm_json(build_args(shards[i]) + " --shard " + std::to_string(i) + "/3");
    EXPECT_EQ(r["shard"], std::to_string(i) + "/3");
    vectors += r["vectors_written"].get<std::size_t>();
  }
  std::string out, log;
  const std::string merged = path("merged_shards.bank");
  EXPECT_EQ(zsm("style merge --out " + merged + " " + shards[0] + " " + shards[1] + " " + shards[2], &out, &log), 1);
  EXPECT_NE(log.find(shards[1]), std::string::npos) << log;
  EXPECT_NE(log.find("incomplete shard"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(merged));
  const json listed = zsm_json("style list --bank " + shards[1]);
  EXPECT_EQ(listed["shard"]["shard"], "1/3");
  EXPECT_EQ(listed["shard"]["complete"], false);

  // What only the shard's own build may write: refused, naming the bank, nothing changed.
  const std::size_t killed_speakers = StyleBank::open_read_only(shards[1]).speakers().size();
  EXPECT_EQ(zsm(build_args(shards[1]), &out, &log), 1);
  EXPECT_NE(log.find("is shard 1/3"), std::string::npos) << log;
  EXPECT_EQ(zsm(build_args(shards[1]) + " --shard 2/3", &out, &log), 1);
  EXPECT_NE(log.find("not 2/3"), std::string::npos) << log;
  EXPECT_EQ(zsm("style add --bank " + shards[1] + " --model " + model() + " --speaker syn_ivory --from " + corpus() + " --replace", &out,
                &log),
            1);
  EXPECT_NE(log.find("style merge"), std::string::npos) << log;
  EXPECT_EQ(zsm(build_args(whole) + " --shard 0/3", &out, &log), 1);  // a whole bank is not made a shard
  EXPECT_NE(log.find("new --bank"), std::string::npos) << log;
  EXPECT_EQ(StyleBank::open_read_only(shards[1]).speakers().size(), killed_speakers);
  EXPECT_FALSE(StyleBank::open_read_only(whole).build_record().has_value());
  // A reader of a shard is warned that its means are partial.
  const auto in_shard0 = StyleBank::open_read_only(shards[0]).speakers();
  ASSERT_FALSE(in_shard0.empty());
  EXPECT_EQ(zsm("style show " + in_shard0.front().speaker + " --bank " + shards[0], &out, &log), 0) << log;
  EXPECT_NE(log.find("shard 0/3"), std::string::npos) << log;

  const json rerun = zsm_json(build_args(shards[1]) + " --shard 1/3");
  EXPECT_EQ(rerun["skipped"].size(), killed_speakers);
  vectors += rerun["vectors_written"].get<std::size_t>();
  for (const auto& s : StyleBank::open_read_only(shards[1]).speakers())
    vectors += std::find(rerun["skipped"].begin(), rerun["skipped"].end(), s.speaker) != rerun["skipped"].end() ? s.segments : 0;
  const json m = zsm_json("style merge --out " + merged + " " + shards[2] + " " + shards[0] + " " + shards[1]);
  EXPECT_EQ(m["shards"], 3);
  EXPECT_EQ(m["vectors"].get<std::size_t>(), vectors);

  const StyleBank a = StyleBank::open_read_only(merged), b = StyleBank::open_read_only(whole);
  EXPECT_EQ(a.checkpoint_hash(), b.checkpoint_hash());
  EXPECT_EQ(a.vector_count(), b.vector_count());
  const auto sa = a.speakers(), sb = b.speakers();
  ASSERT_EQ(sa.size(), sb.size());
  ASSERT_GE(sa.size(), 3u);
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].speaker, sb[i].speaker);
    EXPECT_EQ(sa[i].condition, sb[i].condition);
    EXPECT_EQ(sa[i].segments, sb[i].segments) << sa[i].speaker;
    EXPECT_EQ(a.source_segments(sa[i].speaker), b.source_segments(sb[i].speaker)) << sa[i].speaker;
    ASSERT_EQ(sa[i].mean.size(), sb[i].mean.size());
    for (std::size_t k = 0; k < sa[i].mean.size(); ++k) EXPECT_NEAR(sa[i].mean[k], sb[i].mean[k], 1e-5) << sa[i].speaker;
    EXPECT_NEAR(sa[i].spread, sb[i].spread, 1e-5) << sa[i].speaker;
    const auto va = a.vectors(sa[i].speaker), vb = b.vectors(sb[i].speaker);
    ASSERT_EQ(va.size(), vb.size());
    for (std::size_t r = 0; r < va.size(); ++r) {
      EXPECT_EQ(va[r].interval_id, vb[r].interval_id);
      EXPECT_EQ(va[r].first_frame, vb[r].first_frame);
      ASSERT_EQ(va[r].values.size(), vb[r].values.size());
      for (std::size_t k = 0; k < va[r].values.size(); ++k) EXPECT_NEAR(va[r].values[k], vb[r].values[k], 1e-5);
    }
  }
  // The merged bank is whole: queries read it without a warning, `style add` may complete it.
  EXPECT_EQ(zsm("style show " + in_shard0.front().speaker + " --bank " + merged, &out, &log), 0) << log;
  EXPECT_EQ(log.find("shard"), std::string::npos) << log;
  std::size_t identical = 0, total = 0;
  for (const auto& s : sa) {
    const auto va = a.vectors(s.speaker), vb = b.vectors(s.speaker);
    for (std::size_t r = 0; r < va.size(); ++r, ++total) identical += va[r].values == vb[r].values ? 1 : 0;
  }
  std::printf("sharded vs whole build: %zu of %zu vectors bit-identical\n", identical, total);
}

// Queries (separate processes) keep answering while another process adds speakers (WAL), and
// each sees whole speakers only.
TEST_F(StyleBankE2e, QueriesKeepWorkingWhileAnotherProcessAddsSpeakers) {
  const std::string bank = path("busy.db");
  zsm_json(build_args(bank) + " --speakers syn_upbeat");
  const std::string bin = binary_path();
  const fs::path done = dir_->path() / "writer_done";
  const std::string writer = "( for s in syn_fiery syn_ivory; do " + bin + " -q style add --bank " + bank + " --model " + model() +
                             " --speaker $s --from " + corpus() + " --threads 1 >/dev/null || echo WRITER_FAILED; done; touch " +
                             done.string() + " ) &";
  const std::string reader = "n=0; while [ ! -f " + done.string() + " ] || [ $n -eq 0 ]; do " + bin + " -q style query --bank " + bank +
                             " --speaker syn_upbeat --json || echo READER_FAILED; n=$((n+1)); done; wait";
  std::string out;
  ASSERT_EQ(run_command("bash -c '" + writer + " " + reader + "'", &out, true), 0) << out;
  EXPECT_EQ(out.find("FAILED"), std::string::npos) << out;
  std::size_t answers = 0, most = 0;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto j = json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    ++answers;
    EXPECT_GE(j["matches"].size(), most);  // never fewer speakers than an earlier answer saw
    most = j["matches"].size();
  }
  EXPECT_GE(answers, 1u);
  EXPECT_EQ(zsm_json("style list --bank " + bank)["speakers"].size(), 3u);
}

TEST_F(StyleBankE2e, UserErrorsSayWhatAndWhereAndWriteNothing) {
  const std::string bank = path("errors.db");
  zsm_json(build_args(bank));
  const json before = zsm_json("style list --bank " + bank);
  std::string out, log;

  EXPECT_EQ(zsm("style list --bank " + path("absent.db"), &out, &log), 1);
  EXPECT_NE(log.find("absent.db"), std::string::npos) << log;
  EXPECT_NE(log.find("style build"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(path("absent.db")));

  EXPECT_EQ(zsm("style show nobody --bank " + bank, &out, &log), 1);
  EXPECT_NE(log.find("no speaker nobody"), std::string::npos) << log;
  EXPECT_EQ(zsm("style remove nobody --bank " + bank, &out, &log), 1);
  EXPECT_NE(log.find("nobody"), std::string::npos) << log;
  EXPECT_EQ(zsm("style query --bank " + bank + " --segment nothere:0 --segments", &out, &log), 1);
  EXPECT_NE(log.find("nothere"), std::string::npos) << log;

  // Usage errors: exit 2.
  EXPECT_EQ(zsm("style query --bank " + bank, &out, &log), 2);
  EXPECT_EQ(zsm("style query --bank " + bank + " --speaker a --segment b:0", &out, &log), 2);
  EXPECT_EQ(zsm("style query --bank " + bank + " --segment abc", &out, &log), 2);  // neither an id nor INTERVAL:FRAME
  EXPECT_NE(log.find("expected INTERVAL_ID:FIRST_FRAME or a vector id (42 or #42), got \"abc\""), std::string::npos) << log;
  EXPECT_EQ(zsm("style map --bank " + bank + " --out " + path("map.jpg"), &out, &log), 2);  // the map is a PNG
  EXPECT_FALSE(fs::exists(path("map.jpg")));
  EXPECT_EQ(zsm("style query --bank " + bank + " --speaker syn_ivory --of syn_fiery", &out, &log), 2);  // --of is for --segment
  EXPECT_NE(log.find("--of"), std::string::npos) << log;
  EXPECT_EQ(zsm("style query --bank " + bank + " --segment 123456789012345678901234 --segments", &out, &log), 1);
  EXPECT_NE(log.find("has no vector id"), std::string::npos) << log;
  EXPECT_EQ(zsm(build_args(bank) + " --split validation", &out, &log), 2);

  // A vector of another width.
  write_npy_float32(path("short.npy"), Array2D<float>(1, 3, 1.f));
  EXPECT_EQ(zsm("style query --bank " + bank + " --vector " + path("short.npy"), &out, &log), 1);
  EXPECT_NE(log.find("short.npy"), std::string::npos) << log;

  // Another checkpoint: refused by build, add and by a query that names its model; bank unchanged.
  EXPECT_EQ(zsm("style build --db " + db() + " --model " + other_model() + " --bank " + bank, &out, &log), 1);
  EXPECT_NE(log.find(bank), std::string::npos) << log;
  EXPECT_NE(log.find("checkpoint"), std::string::npos) << log;
  EXPECT_EQ(zsm("style add --bank " + bank + " --model " + other_model() + " --speaker syn_ivory --from " + corpus() + " --replace",
                &out, &log),
            1);
  EXPECT_NE(log.find("never mix"), std::string::npos) << log;
  EXPECT_EQ(zsm("style query --bank " + bank + " --speaker syn_ivory --model " + other_model(), &out, &log), 1);
  EXPECT_NE(log.find("checkpoint"), std::string::npos) << log;
  EXPECT_EQ(zsm_json("style list --bank " + bank), before);

  // Adding a speaker already there, without --replace.
  EXPECT_EQ(zsm("style add --bank " + bank + " --model " + model() + " --speaker syn_ivory --from " + corpus(), &out, &log), 1);
  EXPECT_NE(log.find("--replace"), std::string::npos) << log;
  EXPECT_EQ(zsm_json("style list --bank " + bank), before);
  // --replace from a folder where one of the speaker's intervals is damaged: refused, the bank's
  // speaker kept whole (not swapped for the part that could be read).
  const fs::path damaged = path("damaged_corpus");
  fs::copy(corpus(), damaged, fs::copy_options::recursive);
  fs::path victim;
  for (const auto& e : fs::directory_iterator(damaged / "processed" / "syn_ivory"))
    if (e.path().extension() == ".h5" && (victim.empty() || e.path() < victim)) victim = e.path();
  ASSERT_FALSE(victim.empty());
  std::ofstream(victim, std::ios::binary | std::ios::trunc) << "not HDF5";
  EXPECT_EQ(zsm("style add --bank " + bank + " --model " + model() + " --speaker syn_ivory --from " + damaged.string() + " --replace", &out,
                &log),
            1);
  EXPECT_NE(log.find("the bank's syn_ivory is kept as it was"), std::string::npos) << log;
  EXPECT_NE(log.find(victim.filename().string()), std::string::npos) << log;
  EXPECT_EQ(zsm_json("style list --bank " + bank), before);

  // A truncated and a foreign checkpoint: the message names the file, no bank file is created.
  const std::string bytes = read_text(model());
  std::ofstream(path("truncated.zsm"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(path("foreign.zsm"), std::ios::binary) << "not a checkpoint at all\n";
  EXPECT_EQ(zsm("style build --db " + db() + " --model " + path("truncated.zsm") + " --bank " + path("never.db"), &out, &log), 1);
  EXPECT_NE(log.find(path("truncated.zsm")), std::string::npos) << log;
  EXPECT_NE(log.find("truncated"), std::string::npos) << log;
  EXPECT_EQ(zsm("style add --bank " + path("never.db") + " --model " + path("foreign.zsm") + " --speaker syn_ivory --from " + corpus(),
                &out, &log),
            1);
  EXPECT_NE(log.find(path("foreign.zsm")), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(path("never.db")));
  // Weights that do not fit the config the file claims (it passes the checksum).
  ASSERT_EQ(run_command(std::string(ZSM_CHECKPOINT_CONFIG_SWAP) + " " + model() + " " + path("mixed.zsm") + " d_model 48", &out, true),
            0)
      << out;
  EXPECT_EQ(zsm("style build --db " + db() + " --model " + path("mixed.zsm") + " --bank " + path("never.db"), &out, &log), 1);
  EXPECT_NE(log.find(path("mixed.zsm")), std::string::npos) << log;
  EXPECT_NE(log.find("do not fit"), std::string::npos) << log;
  EXPECT_EQ(zsm("style add --bank " + path("never.db") + " --model " + path("mixed.zsm") + " --speaker syn_ivory --from " + corpus(),
                &out, &log),
            1);
  EXPECT_NE(log.find("do not fit"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(path("never.db")));
  // A folder without the speaker, and one that is not a corpus.
  EXPECT_EQ(zsm("style add --bank " + path("never.db") + " --model " + model() + " --speaker nobody --from " + corpus(), &out, &log), 1);
  EXPECT_NE(log.find("no speaker nobody"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(path("never.db")));

  // A catalog is not a bank; an empty bank is refused by the queries (listing it is fine).
  EXPECT_EQ(zsm("style list --bank " + db(), &out, &log), 1);
  EXPECT_NE(log.find("not a zsm-pipeline style bank"), std::string::npos) << log;
  const std::string empty = path("empty.db");
  zsm_json(build_args(empty) + " --speakers syn_ivory");
  zsm_json("style remove syn_ivory --bank " + empty);
  EXPECT_EQ(zsm_json("style list --bank " + empty)["speakers"].size(), 0u);
  for (const std::string& cmd : std::vector<std::string>{"style query --speaker x", "style map --out " + path("empty.png"),
                                                         "style export --out " + path("empty_export")}) {
    EXPECT_EQ(zsm(cmd + " --bank " + empty, &out, &log), 1) << cmd;
    EXPECT_NE(log.find("holds no speakers"), std::string::npos) << cmd << ": " << log;
  }
  EXPECT_FALSE(fs::exists(path("empty.png")));
  EXPECT_FALSE(fs::exists(path("empty_export")));
}

}  // namespace
}  // namespace zsm::testing
