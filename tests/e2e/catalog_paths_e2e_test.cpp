// Paths in the catalog, end to end with the real binaries: ingest with relative or absolute ROOT
// and --db from one working directory, train from another; a corpus moved together with its
// catalog; a corpus moved without it (--corpus-root); and the main job's own script
// (scripts/main-job.sh: ingest, train, style bank, zero-shot enrolment, synthesis, render) with its
// default relative out/, as the README runs it, and rerun.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;

// With its audio files: the study kit of the main job plays them (a silent stimulus is a problem).
const char* kSmallCorpus = "--speakers 3 --unseen 1 --minutes-per-speaker 0.3 --seed 5 --threads 2";

class CatalogPathsE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_paths_e2e");
    fs::create_directories(dir_->path() / "work");
    fs::create_directories(dir_->path() / "elsewhere");
    write_small_model_config((dir_->path() / "tiny.json").string());
    std::string out;
    ASSERT_EQ(run_command("cd " + (dir_->path() / "work").string() + " && " + binary_path() +
                              " -q synth-corpus --out out/corpus " + kSmallCorpus,
                          &out, true),
              0)
        << out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dir() { return dir_->path(); }
  // Runs zsm-pipeline in `cwd`.
  static int zsm(const fs::path& cwd, const std::string& args, std::string* out) {
    return run_command("cd " + cwd.string() + " && " + binary_path() + " " + args, out, true);
  }
  static std::string train_args(const std::string& db, const std::string& model) {
    return "train --db " + db + " --config " + (dir() / "tiny.json").string() + " --out " + model + " --threads 1";
  }
  static TempDir* dir_;
};
TempDir* CatalogPathsE2e::dir_ = nullptr;

TEST_F(CatalogPathsE2e, RelativeIngestThenTrainFromAnotherFolder) {
  std::string out;
  ASSERT_EQ(zsm(dir() / "work", "-q ingest out/corpus --db out/relative.db", &out), 0) << out;
  ASSERT_EQ(zsm(dir() / "elsewhere", train_args("../work/out/relative.db", "m.zsm"), &out), 0) << out;
  EXPECT_EQ(out.find("skipping interval"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir() / "elsewhere" / "m.zsm"));
}

TEST_F(CatalogPathsE2e, AbsoluteIngestThenTrainFromAnotherFolder) {
  std::string out;
  const std::string db = (dir() / "absolute.db").string();
  ASSERT_EQ(zsm(dir() / "elsewhere", "-q ingest " + (dir() / "work" / "out" / "corpus").string() + " --db " + db, &out), 0) << out;
  ASSERT_EQ(zsm(dir() / "work", train_args(db, (dir() / "abs.zsm").string()), &out), 0) << out;
  EXPECT_EQ(out.find("skipping interval"), std::string::npos) << out;
}

TEST_F(CatalogPathsE2e, CorpusMovedWithItsCatalogStillTrains_MovedAloneNeedsCorpusRoot) {
  std::string out;
  // A copy of corpus + catalog side by side, then moved to a new place.
  const fs::path first = dir() / "first";
  fs::create_directories(first);
  fs::copy(dir() / "work" / "out" / "corpus", first / "corpus", fs::copy_options::recursive);
  ASSERT_EQ(zsm(first, "-q ingest corpus --db catalog.db", &out), 0) << out;
  const fs::path moved = dir() / "moved";
  fs::rename(first, moved);
  ASSERT_EQ(zsm(dir(), train_args("moved/catalog.db", "moved.zsm"), &out), 0) << out;
  EXPECT_EQ(out.find("skipping interval"), std::string::npos) << out;

  // The corpus alone moves away: one message that names the old root and the way out.
  fs::rename(moved / "corpus", dir() / "corpus_alone");
  EXPECT_EQ(zsm(dir(), train_args("moved/catalog.db", "alone.zsm"), &out), 1) << out;
  EXPECT_NE(out.find((first / "corpus").string()), std::string::npos) << out;  // the root ingest recorded
  EXPECT_NE(out.find("--corpus-root"), std::string::npos) << out;
  EXPECT_EQ(out.find("skipping interval"), std::string::npos) << out;
  ASSERT_EQ(zsm(dir(), train_args("moved/catalog.db", "alone.zsm") + " --corpus-root corpus_alone", &out), 0) << out;
}

TEST_F(CatalogPathsE2e, MainJobScriptWithItsDefaultRelativeOut) {
  // The README's main job as scripts/main-job.sh runs it, in a fresh folder, with out/ by default.
  const fs::path fresh = dir() / "fresh";
  fs::create_directories(fresh);
  std::string out;
  const std::string env = "ZSM_BIN=" + binary_path() + " ZSM_THREADS=1 ZSM_SYNTH_ARGS='" + kSmallCorpus +
                          "' ZSM_TRAIN_ARGS='--config " + (dir() / "tiny.json").string() + "'";
  const int rc = run_command("cd " + fresh.string() + " && " + env + " bash " + (fs::path(source_dir()) / "scripts" / "main-job.sh").string(),
                             &out, true);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("main job done"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(fresh / "out" / "model.zsm")) << out;
  EXPECT_TRUE(fs::exists(fresh / "out" / "bank.db")) << out;
  EXPECT_TRUE(fs::exists(fresh / "out" / "bank-map.png")) << out;
  std::size_t transfers = 0;
  for (const auto& e : fs::directory_iterator(fresh / "out" / "synthesized"))
    transfers += e.path().extension() == ".h5" || e.path().extension() == ".mp4";
  EXPECT_EQ(transfers, 2u) << out;  // the transfer and its video
  EXPECT_TRUE(fs::exists(fresh / "out" / "evaluation" / "report.json")) << out;
  EXPECT_NE(out.find("model's worst share"), std::string::npos) << out;  // evaluate's headline table
  // The study kit of three pairs: its page and its key (a header and at least the three stimuli).
  EXPECT_TRUE(fs::exists(fresh / "out" / "study" / "kit" / "index.html")) << out;
  std::ifstream key(fresh / "out" / "study" / "key.csv");
  std::size_t transfer_rows = 0;
  for (std::string line; std::getline(key, line);) transfer_rows += line.find(",transfer,") != std::string::npos;
  EXPECT_EQ(transfer_rows, 3u) << out;
  EXPECT_EQ(out.find("skipping interval"), std::string::npos) << out;
  // A rerun completes without training again, and the bank stays valid for the same checkpoint.
  out.clear();
  ASSERT_EQ(run_command("cd " + fresh.string() + " && " + env + " bash " + (fs::path(source_dir()) / "scripts" / "main-job.sh").string(),
                        &out, true),
            0)
      << out;
  EXPECT_NE(out.find("the checkpoint already has"), std::string::npos) << out;
  // A rerun with another config (an update of the `cpu` recipe): the old checkpoint is kept
  // aside, not lost, and a new one trained; every later step runs on the new model.
  const fs::path other = dir() / "tiny_other.json";
  write_small_model_config(other.string(), 16, 32, 1);  // another train_hop: another config
  out.clear();
  // And the corpus' audio files gone (as synth-corpus --no-audio-files makes it): the job goes on
  // without a study kit, and says so.
  fs::remove_all(fresh / "out" / "corpus" / "raw");
  const std::string other_env = "ZSM_BIN=" + binary_path() + " ZSM_THREADS=1 ZSM_SYNTH_ARGS='" + kSmallCorpus +
                                "' ZSM_TRAIN_ARGS='--config " + other.string() + "'";
  ASSERT_EQ(run_command("cd " + fresh.string() + " && " + other_env + " bash " + (fs::path(source_dir()) / "scripts" / "main-job.sh").string(),
                        &out, true),
            0)
      << out;
  EXPECT_NE(out.find("main job: out/model.zsm was trained with another config (above); kept as out/model.before-"), std::string::npos)
      << out;
  EXPECT_NE(out.find("main job done"), std::string::npos) << out;
  EXPECT_NE(out.find("main job: out/corpus has no audio files (raw/<speaker>_cropped/): no study kit"), std::string::npos) << out;
  EXPECT_NE(out.find("no study kit (the corpus has no audio files), evaluation out/evaluation/report.md"), std::string::npos) << out;
  std::size_t aside = 0;
  for (const auto& e : fs::directory_iterator(fresh / "out"))
    aside += e.path().filename().string().rfind("model.before-", 0) == 0 && e.path().extension() == ".zsm";
  EXPECT_EQ(aside, 1u) << out;
  EXPECT_FALSE(fs::exists(fresh / "out" / ".train-resume.log"));
}

}  // namespace
}  // namespace zsm::testing
