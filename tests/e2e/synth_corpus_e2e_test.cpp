// zsm-pipeline synth-corpus, run as a user would: the corpus it writes is catalogued by
// `zsm-pipeline ingest` with no failure, and --video gives an mp4 per interval.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "storage/pats_h5.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {
namespace fs = std::filesystem;
using zsm::testing::binary_path;
using zsm::testing::run_command;
using zsm::testing::TempDir;

TEST(SynthCorpusE2e, IngestCataloguesTheCorpusWithNoFailure) {
  TempDir dir("zsm_e2e_synth");
  const std::string out = (dir / "corpus").string();
  std::string text;
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out +
                            " --speakers 3 --unseen 1 --minutes-per-speaker 0.2 --seed 3 --json",
                        &text),
            0)
      << text;
  const auto summary = nlohmann::json::parse(text);
  EXPECT_EQ(summary.at("ok"), true);
  const auto intervals = summary.at("intervals").get<std::size_t>();
  EXPECT_GE(intervals, 9u);
  EXPECT_EQ(summary.at("speakers").get<int>(), 3);
  EXPECT_GT(summary.at("counterfactuals").get<int>(), 0);
  for (const char* f : {"cmu_intervals_df.csv", "style_params.csv", "counterfactuals.csv", "manifests/speakers.csv",
                        "manifests/eval_pairs.csv"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;

  std::string ingest;
  const int rc = run_command(binary_path() + " -q ingest " + out + " --db " + (dir / "catalog.db").string() + " --json", &ingest);
  ASSERT_EQ(rc, 0) << ingest;
  const auto report = nlohmann::json::parse(ingest);
  EXPECT_EQ(report.at("intervals_ok").get<std::size_t>(), intervals);
  EXPECT_EQ(report.at("intervals_failed").get<int>(), 0);
  EXPECT_EQ(report.at("speakers").get<int>(), 3);
  EXPECT_TRUE(report.at("notes").empty()) << report.at("notes").dump();  // every PATS key is there

  // A smaller corpus over it replaces it: the earlier one's files it does not have are removed, so
  // it ingests with no file without its row.
  text.clear();
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out + " --speakers 2 --unseen 0 --minutes-per-speaker 0.1 --seed 4 --json",
                        &text),
            0)
      << text;
  const auto smaller = nlohmann::json::parse(text);
  EXPECT_GT(smaller.at("stale_files_removed").get<std::size_t>(), 0u);
  ingest.clear();
  ASSERT_EQ(run_command(binary_path() + " -q ingest " + out + " --db " + (dir / "catalog2.db").string() + " --json", &ingest), 0) << ingest;
  EXPECT_EQ(nlohmann::json::parse(ingest).at("intervals_ok").get<std::size_t>(), smaller.at("intervals").get<std::size_t>());
  // A speaker folder a user added beside the corpus' own is not its to remove.
  fs::create_directories(fs::path(out) / "processed" / "mine");
  fs::create_directories(fs::path(out) / "raw" / "mine_cropped");
  std::ofstream(fs::path(out) / "processed" / "mine" / "1.h5") << "mine";
  std::ofstream(fs::path(out) / "raw" / "mine_cropped" / "1.mp4") << "mine";
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out + " --speakers 2 --unseen 0 --minutes-per-speaker 0.1 --seed 4", &text), 0)
      << text;
  EXPECT_TRUE(fs::exists(fs::path(out) / "processed" / "mine" / "1.h5"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "raw" / "mine_cropped" / "1.mp4"));
  EXPECT_FALSE(fs::exists(fs::path(out) / ".synth-corpus-speakers"));  // a finished run leaves no list
  // A run killed before its sweep leaves the list of the speakers whose folders it may have left
  // (style_params.csv names the new ones by then): the rerun sweeps them.
  fs::create_directories(fs::path(out) / "processed" / "syn_gone");
  std::ofstream(fs::path(out) / "processed" / "syn_gone" / "7.h5") << "stale";
  std::ofstream(fs::path(out) / ".synth-corpus-speakers") << "syn_gone\n../outside\n";
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out + " --speakers 2 --unseen 0 --minutes-per-speaker 0.1 --seed 4", &text), 0)
      << text;
  EXPECT_FALSE(fs::exists(fs::path(out) / "processed" / "syn_gone" / "7.h5"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "processed" / "mine" / "1.h5"));
  EXPECT_FALSE(fs::exists(fs::path(out) / ".synth-corpus-speakers"));
  // Nor is a folder with PATS files and no CSV yet (a download in progress): refused, kept.
  const fs::path download = dir / "download";
  fs::create_directories(download / "processed" / "oliver");
  std::ofstream(download / "processed" / "oliver" / "1.h5") << "oliver";
  text.clear();
  EXPECT_EQ(run_command(binary_path() + " -q synth-corpus --out " + download.string() + " --speakers 2 --unseen 0 --minutes-per-speaker 0.1",
                        &text, true),
            1)
      << text;
  EXPECT_NE(text.find("holds processed but no style_params.csv: no synthetic corpus wrote it"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(download / "processed" / "oliver" / "1.h5"));
  EXPECT_FALSE(fs::exists(download / "style_params.csv"));
  // A PATS corpus it did not write is refused, and kept as it was.
  fs::remove(fs::path(out) / "style_params.csv");
  const auto csv_size = fs::file_size(fs::path(out) / "cmu_intervals_df.csv");
  EXPECT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out + " --speakers 2 --unseen 0 --minutes-per-speaker 0.1", &text, true), 1)
      << text;
  EXPECT_NE(text.find("holds a PATS corpus synth-corpus did not write"), std::string::npos) << text;
  EXPECT_EQ(fs::file_size(fs::path(out) / "cmu_intervals_df.csv"), csv_size);
}

// corpus-floor on the corpus synth-corpus wrote: every counterfactual pair measured, exit 0, the
// figures as JSON; a folder that is not there is a usage error (exit 2).
TEST(SynthCorpusE2e, CorpusFloorMeasuresEveryPair) {
  TempDir dir("zsm_e2e_floor");
  const std::string out = (dir / "corpus").string();
  std::string text;
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out +
                            " --speakers 3 --unseen 1 --minutes-per-speaker 0.2 --seed 5 --no-audio-files --json",
                        &text),
            0)
      << text;
  const auto pairs = nlohmann::json::parse(text).at("counterfactuals").get<std::size_t>();
  std::string floor;
  ASSERT_EQ(run_command(binary_path() + " -q corpus-floor --corpus " + out + " --draws 8 --json", &floor), 0) << floor;
  const auto f = nlohmann::json::parse(floor);
  EXPECT_EQ(f.at("pairs").size(), pairs);
  EXPECT_TRUE(f.at("failures").empty());
  EXPECT_EQ(f.at("ok"), true);
  std::size_t counted = 0;
  for (const auto& [condition, c] : f.at("conditions").items()) {
    counted += c.at("pairs").get<std::size_t>();
    EXPECT_LT(c.at("mean").at("floor_l1").get<double>(), c.at("mean").at("redraw_l1").get<double>()) << condition;
  }
  EXPECT_EQ(counted, pairs);
  std::string table;
  ASSERT_EQ(run_command(binary_path() + " -q corpus-floor --corpus " + out + " --draws 2", &table), 0) << table;
  EXPECT_NE(table.find("floor L1"), std::string::npos) << table;
  EXPECT_EQ(run_command(binary_path() + " -q corpus-floor --corpus " + (dir / "nowhere").string(), &text, true), 2) << text;
}

TEST(SynthCorpusE2e, VideoFlagWritesAnMp4PerInterval) {
  TempDir dir("zsm_e2e_synth_video");
  const std::string out = (dir / "corpus").string();
  std::string text;
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + out +
                            " --speakers 2 --unseen 0 --minutes-per-speaker 0.1 --video --no-audio-files --json",
                        &text),
            0)
      << text;
  const auto summary = nlohmann::json::parse(text);
  EXPECT_EQ(summary.at("videos").get<std::size_t>(), summary.at("intervals").get<std::size_t>());
  std::size_t mp4 = 0, mp3 = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(out) / "raw")) {
    if (e.path().extension() == ".mp4") {
      ++mp4;
      EXPECT_GT(fs::file_size(e.path()), 10000u) << e.path();
    }
    mp3 += e.path().extension() == ".mp3";
  }
  EXPECT_EQ(mp4, summary.at("intervals").get<std::size_t>());
  EXPECT_EQ(mp3, 0u);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int synth(const std::string& out, const std::string& flags) {
  std::string text;
  const int rc = run_command(binary_path() + " -q synth-corpus --out " + out + " " + flags, &text, true);
  EXPECT_EQ(rc, 0) << text;
  return rc;
}

// Same seed, same h5 datasets byte for byte: two fresh processes write the same corpus.
TEST(SynthCorpusE2e, SameSeedSameDatasetsAndManifests) {
  TempDir dir("zsm_e2e_synth_det");
  const std::string flags = "--speakers 3 --unseen 1 --minutes-per-speaker 0.2 --seed 8 --no-audio-files";
  const fs::path a = dir / "a", b = dir / "b", m = dir / "m";
  ASSERT_EQ(synth(a.string(), flags), 0);
  ASSERT_EQ(synth(b.string(), flags), 0);
  ASSERT_EQ(synth(m.string(), flags + " --manifests-only"), 0);
  for (const char* f : {"cmu_intervals_df.csv", "style_params.csv", "counterfactuals.csv", "manifests/speakers.csv",
                        "manifests/eval_pairs.csv", "manifests/transcripts.csv"}) {
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
    EXPECT_EQ(slurp(a / f), slurp(m / f)) << f << " (--manifests-only)";
  }
  EXPECT_FALSE(fs::exists(m / "processed"));
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (e.path().extension() != ".h5") continue;
    const fs::path twin = b / fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(twin)) << twin;
    const PatsInterval x = read_pats_interval(e.path().string()), y = read_pats_interval(twin.string());
    EXPECT_EQ(x.pose_data->values, y.pose_data->values) << e.path();
    EXPECT_EQ(x.pose_normalize->values, y.pose_normalize->values) << e.path();
    EXPECT_EQ(x.pose_confidence->values, y.pose_confidence->values) << e.path();
    if (x.log_mel_400) {
      EXPECT_EQ(x.log_mel_400->values, y.log_mel_400->values) << e.path();
      EXPECT_EQ(x.log_mel_512->values, y.log_mel_512->values) << e.path();
      EXPECT_EQ(*x.silence, *y.silence) << e.path();
      EXPECT_EQ(x.text_bert->values, y.text_bert->values) << e.path();
      EXPECT_EQ(*x.text_tokens, *y.text_tokens) << e.path();
      EXPECT_EQ(x.text_w2v->values, y.text_w2v->values) << e.path();
    }
    EXPECT_EQ(x.attributes, y.attributes);
    ++files;
  }
  EXPECT_GT(files, 9u);
  // Another seed: other styles, other poses.
  const fs::path c = dir / "c";
  ASSERT_EQ(synth(c.string(), "--speakers 3 --unseen 1 --minutes-per-speaker 0.2 --seed 9 --manifests-only"), 0);
  EXPECT_NE(slurp(a / "style_params.csv"), slurp(c / "style_params.csv"));
}

// data_manifests/synthetic-default/ holds the default corpus' manifests: the generator with its
// defaults must still write exactly them.
TEST(SynthCorpusE2e, DefaultsReproduceTheShippedManifests) {
  const fs::path shipped = fs::path(__FILE__).parent_path().parent_path().parent_path() / "data_manifests" / "synthetic-default";
  ASSERT_TRUE(fs::exists(shipped / "speakers.csv")) << shipped;
  TempDir dir("zsm_e2e_synth_default");
  ASSERT_EQ(synth(dir.str(), "--manifests-only"), 0);
  EXPECT_EQ(slurp(dir / "manifests/speakers.csv"), slurp(shipped / "speakers.csv"));
  EXPECT_EQ(slurp(dir / "style_params.csv"), slurp(shipped / "style_params.csv"));
  EXPECT_EQ(slurp(dir / "counterfactuals.csv"), slurp(shipped / "counterfactuals.csv"));
  EXPECT_EQ(slurp(dir / "manifests/eval_pairs.csv"), slurp(shipped / "eval_pairs.csv"));
}

TEST(SynthCorpusE2e, HelpListsTheFlagsAndBadFlagsAreUsageErrors) {
  std::string help;
  ASSERT_EQ(run_command(binary_path() + " synth-corpus --help", &help), 0);
  for (const char* flag : {"--out", "--speakers", "--unseen", "--minutes-per-speaker", "--seed", "--video", "--json",
                           "--no-audio-files", "--manifests-only"})
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  std::string err;
  EXPECT_EQ(run_command(binary_path() + " synth-corpus --out /tmp/x --speakers 1", &err, true), 2) << err;
  EXPECT_EQ(run_command(binary_path() + " synth-corpus", &err, true), 2) << err;
  err.clear();
  EXPECT_EQ(run_command(binary_path() + " synth-corpus --out /tmp/x --speakers 2 --unseen 3", &err, true), 2) << err;  // counts that do not fit
  EXPECT_NE(err.find("--unseen must be at least 0 and leave at least 2 seen speakers"), std::string::npos) << err;
}

}  // namespace
}  // namespace zsm
