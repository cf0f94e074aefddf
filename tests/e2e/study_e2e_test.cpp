// `study` and `study score` end to end with the real binary: a small synthetic corpus (with its
// audio files), a small model trained here, a bank of its speakers, and a kit of two pairs from the
// corpus' eval_pairs.csv; hand-made answers scored; the page run in Debian's headless Chromium
// (skipped, saying so, where chromium is not installed), its own export scored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "storage/intervals_csv.h"
#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct KeyRow {
  std::string id, kind, side;
  std::size_t session = 0, position = 0;
};

std::vector<KeyRow> read_key(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  std::vector<KeyRow> rows;
  while (std::getline(in, line)) {
    const auto f = split_csv_line(line);
    rows.push_back({f[col["stimulus"]], f[col["kind"]], f[col["model_side"]], std::stoul(f[col["session"]]), std::stoul(f[col["position"]])});
  }
  return rows;
}

class StudyE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_study_e2e");
    write_small_model_config((dir() / "small.json").string());
    std::string out;
    ASSERT_EQ(zsm("-q synth-corpus --out " + corpus() + " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 6 --threads 2", &out), 0) << out;
    ASSERT_EQ(zsm("-q ingest " + corpus() + " --db " + db(), &out), 0) << out;
    ASSERT_EQ(zsm("-q train --db " + db() + " --config " + (dir() / "small.json").string() + " --out " + model() + " --threads 1", &out), 0)
        << out;
    std::ifstream speakers(fs::path(corpus()) / "manifests" / "speakers.csv");
    std::string line, seen, unseen;
    std::getline(speakers, line);
    while (std::getline(speakers, line)) {
      const auto comma = line.find(',');
      if (line.substr(comma + 1) == "unseen") unseen = line.substr(0, comma);
      else seen += (seen.empty() ? "" : ",") + line.substr(0, comma);
    }
    ASSERT_EQ(zsm("-q style build --db " + db() + " --model " + model() + " --bank " + bank() + " --speakers " + seen, &out), 0) << out;
    ASSERT_EQ(zsm("-q style add --bank " + bank() + " --model " + model() + " --speaker " + unseen + " --from " + corpus(), &out), 0) << out;
    // Two pairs of the corpus' own evaluation pairs: the first seen and the first unseen target.
    std::ifstream eval(fs::path(corpus()) / "manifests" / "eval_pairs.csv");
    std::string header, seen_row, unseen_row;
    std::getline(eval, header);
    while (std::getline(eval, line)) {
      if (line.find(",seen,") != std::string::npos && seen_row.empty()) seen_row = line;
      if (line.find(",unseen,") != std::string::npos && unseen_row.empty()) unseen_row = line;
    }
    ASSERT_FALSE(seen_row.empty() || unseen_row.empty());
    std::ofstream(pairs()) << header << "\n" << seen_row << "\n" << unseen_row << "\n";
    ASSERT_EQ(zsm_stdout("-q " + study("--out " + kit() + " --seed 4 --per-session 2 --json"), &report_), 0) << report_;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dir() { return dir_->path(); }
  static std::string corpus() { return (dir() / "corpus").string(); }
  static std::string db() { return (dir() / "catalog.db").string(); }
  static std::string model() { return (dir() / "small.zsm").string(); }
  static std::string bank() { return (dir() / "bank.db").string(); }
  static std::string pairs() { return (dir() / "pairs.csv").string(); }
  static std::string kit() { return (dir() / "kit").string(); }
  static std::string study(const std::string& rest) {
    return "study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + pairs() + " --threads 1 --canvas 320x240 " + rest;
  }
  static int zsm(const std::string& args, std::string* out) { return run_command(binary_path() + " " + args, out, true); }
  static int zsm_stdout(const std::string& args, std::string* out) { return run_command(binary_path() + " " + args, out, false); }
  static TempDir* dir_;
  static std::string report_;
};
TempDir* StudyE2e::dir_ = nullptr;
std::string StudyE2e::report_;

TEST_F(StudyE2e, KitHoldsTheVideosTheKeyAndThePage) {
  const fs::path k(kit());
  const auto key = read_key(k / "key.csv");
  std::size_t transfers = 0, checks = 0;
  std::string sides;
  for (const auto& r : key) {
    if (r.kind == "transfer") {
      ++transfers;
      sides += r.side;
      EXPECT_TRUE(r.side == "A" || r.side == "B") << r.id;
      for (const char* part : {"A", "B", "reference", "triplet"}) {
        const fs::path video = k / "kit" / "videos" / (r.id + "_" + part + ".mp4");
        ASSERT_TRUE(fs::exists(video)) << video;
        EXPECT_GT(fs::file_size(video), 1000u) << video;
      }
    } else {
      ++checks;
      EXPECT_EQ(r.kind, "attention");
      EXPECT_EQ(r.side, "-");
    }
  }
  EXPECT_EQ(transfers, 2u);
  EXPECT_EQ(checks, 2u);  // one session of two: a check at its start and one in its middle
  EXPECT_EQ(key.front().kind, "attention");
  // The two transfers' models: one on each side (balanced).
  EXPECT_TRUE(sides == "AB" || sides == "BA") << sides;
  for (const char* f : {"index.html", "study.js", "study.css", "stimuli.js"}) EXPECT_TRUE(fs::exists(k / "kit" / f)) << f;
  const std::string stimuli = slurp(k / "kit" / "stimuli.js");
  EXPECT_EQ(stimuli.find("model"), std::string::npos);
  EXPECT_NE(stimuli.find("<svg"), std::string::npos);  // the training picture
  for (const auto& e : fs::directory_iterator(k / "poses")) EXPECT_EQ(e.path().extension(), ".h5");
  const auto j = nlohmann::json::parse(report_);
  EXPECT_EQ(j["pairs"], 2);
  EXPECT_EQ(j["videos"], 8);
  EXPECT_TRUE(j["problems"].empty()) << report_;
  // The same seed makes the same key; another seed is allowed to differ but still balanced.
  std::string out;
  ASSERT_EQ(zsm(study("--out " + (dir() / "kit_again").string() + " --seed 4 --per-session 2"), &out), 0) << out;
  EXPECT_EQ(slurp(k / "key.csv"), slurp(dir() / "kit_again" / "key.csv"));
}

TEST_F(StudyE2e, ScoresHandMadeAnswersFromTheKitsKey) {
  const auto key = read_key(fs::path(kit()) / "key.csv");
  // P1 and P2 always pick the model's side, "very similar" (oriented 5); P3 the source's (1); P4
  // fails the attention check.
  const fs::path responses = dir() / "hand.csv";
  std::ofstream out_file(responses);
  out_file << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n";
  for (const std::string p : {"P1", "P2", "P3", "P4"})
    for (const auto& r : key) {
      int answer = 3;
      if (r.kind == "transfer") answer = (r.side == "B") == (p != "P3") ? 5 : 1;
      else if (p == "P4") answer = 1;
      out_file << p << "," << r.session << "," << r.id;
      for (int f = 0; f < 6; ++f) out_file << "," << answer;
      out_file << "\n";
    }
  out_file.close();
  std::string out;
  ASSERT_EQ(zsm_stdout("-q study score --key " + kit() + "/key.csv --responses " + responses.string() + " --json", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["participants"]["total"], 4);
  EXPECT_EQ(j["participants"]["included"], 3);
  EXPECT_EQ(j["participants"]["excluded_attention"], 1);
  ASSERT_EQ(j["factors"].size(), 6u);
  for (const auto& f : j["factors"]) {
    EXPECT_NEAR(f["mean"].get<double>(), (5.0 + 5.0 + 1.0) / 3, 1e-9) << f.dump();
    EXPECT_EQ(f["n"], 3);
    EXPECT_LT(f["ci_low"].get<double>(), f["mean"].get<double>());
  }
  EXPECT_EQ(j["paired_t_tests"].size(), 15u);
  // Text output names the exclusion; no participant at all is a failure.
  ASSERT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + responses.string(), &out), 0) << out;
  EXPECT_NE(out.find("P4: failed the attention check"), std::string::npos) << out;
  const fs::path empty = dir() / "empty.csv";
  std::ofstream(empty) << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n";
  EXPECT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + empty.string(), &out), 1) << out;
}

TEST_F(StudyE2e, HeadlessChromiumAnswersExportsAndTheExportIsScored) {
  std::string where;
  if (run_command("command -v chromium", &where) != 0)
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the study page is not tested in a browser here";
  const std::string page = "file://" + (fs::absolute(kit()) / "kit" / "index.html").string();
  const std::string browser = "timeout 120 chromium --headless --disable-gpu --no-sandbox --virtual-time-budget=5000 --dump-dom ";
  std::string dom;
  ASSERT_EQ(run_command(browser + "'" + page + "?autofill=1&participant=browser&session=1' 2>/dev/null", &dom), 0) << dom;
  const auto open = dom.find("<pre id=\"export\">"), close = dom.find("</pre>", open);
  ASSERT_NE(open, std::string::npos) << dom;
  const std::string csv = dom.substr(open + 17, close - open - 17);
  const fs::path exported = dir() / "browser.csv";
  std::ofstream(exported) << csv;
  // What the page's autofill answers: 3 where A and B are the same video, else ((k + q) % 5) + 1
  // for the session's k-th stimulus (0-based) and question q; oriented by the key.
  const auto key = read_key(fs::path(kit()) / "key.csv");
  std::vector<double> expected(6, 0.0);
  std::size_t transfers = 0;
  for (const auto& r : key) {
    if (r.session != 1 || r.kind != "transfer") continue;
    ++transfers;
    for (std::size_t q = 0; q < 6; ++q) {
      const int answer = static_cast<int>((r.position - 1 + q) % 5) + 1;
      expected[q] += r.side == "B" ? answer : 6 - answer;
    }
  }
  std::string out;
  ASSERT_EQ(zsm_stdout("-q study score --key " + kit() + "/key.csv --responses " + exported.string() + " --json", &out), 0) << out << csv;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["participants"]["included"], 1);
  for (std::size_t q = 0; q < 6; ++q) EXPECT_NEAR(j["factors"][q]["mean"].get<double>(), expected[q] / static_cast<double>(transfers), 1e-9) << q;
  // A stimulus page shows the three videos and the six questions.
  ASSERT_EQ(run_command(browser + "'" + page + "?participant=browser&session=1&show=2' 2>/dev/null", &dom), 0);
  std::size_t videos = 0, questions = 0;
  for (std::size_t at = 0; (at = dom.find("<video", at)) != std::string::npos; ++at) ++videos;
  for (std::size_t at = 0; (at = dom.find("class=\"question\"", at)) != std::string::npos; ++at) ++questions;
  EXPECT_EQ(videos, 3u);
  EXPECT_EQ(questions, 6u);
  EXPECT_NE(dom.find("Animation A"), std::string::npos);
  EXPECT_NE(dom.find("Reference"), std::string::npos);
}

TEST_F(StudyE2e, BadPairsAreReportedAndNoPairAtAllIsAFailure) {
  const fs::path bad = dir() / "bad_pairs.csv";
  std::ofstream(bad) << "source,target_speaker\n999999,nobody\n";
  std::string out;
  EXPECT_EQ(zsm("study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + bad.string() + " --out " +
                    (dir() / "bad_kit").string() + " --threads 1",
                &out),
            1)
      << out;
  EXPECT_NE(out.find("999999"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() / "bad_kit"));  // nothing written
  EXPECT_EQ(zsm("study --db " + db() + " --out x", &out), 2) << out;  // usage: --bank, --model, --pairs missing
}

}  // namespace
}  // namespace zsm::testing
