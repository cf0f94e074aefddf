// The real binary: `ingest --shard` (I/N and from Slurm's environment) and `catalog merge`, as a
// user runs them, against a single ingest; the flag's usage errors and a merge's refusal.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "tests/support/catalog_content.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using testing::binary_path;
using testing::run_command;
using testing::quote;

TEST(ShardE2E, IngestShardsAndCatalogMergeGiveTheCatalogOfOneIngest) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  testing::write_mixed_pats_corpus(root);
  const auto db = [&](const std::string& name) { return quote((dir / name).string()); };
  const std::string ingest = "env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT -u SLURM_ARRAY_TASK_MIN " +
                             binary_path() + " ingest " + quote(root) + " --jobs 1 ";
  ASSERT_EQ(run_command(ingest + "--db " + db("single.db") + " 2>/dev/null", nullptr), 1);  // 4 bad intervals

  std::string out;
  const int rc0 = run_command(ingest + "--db " + db("s0.db") + " --shard 0/2 --json", &out);
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["shard"], "0/2");
  EXPECT_EQ(rc0, j["intervals_failed"] == 0 ? 0 : 1);
  // Shard 1 from a Slurm array task's environment (--array=1-2: task 2 is shard 1).
  out.clear();
  run_command("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=2 " + binary_path() + " ingest " +
                  quote(root) + " --jobs 1 --db " + db("s1.db") + " --shard slurm --json",
              &out);
  EXPECT_EQ(nlohmann::json::parse(out)["shard"], "1/2");
  EXPECT_EQ(j["intervals_ok"].get<int>() + nlohmann::json::parse(out)["intervals_ok"].get<int>(), 8);
  out.clear();
  ASSERT_EQ(run_command(binary_path() + " catalog stats --json --db " + db("s1.db"), &out), 0);
  EXPECT_EQ(nlohmann::json::parse(out)["shard"], "1/2");
  EXPECT_EQ(nlohmann::json::parse(out)["ingest_state"], "complete");

  out.clear();
  ASSERT_EQ(run_command(binary_path() + " catalog merge --out " + db("merged.db") + " " + db("s0.db") + " " + db("s1.db") +
                            " --json",
                        &out),
            0);
  EXPECT_EQ(nlohmann::json::parse(out)["intervals"], 8);
  EXPECT_EQ(nlohmann::json::parse(out)["ok"], true);
  EXPECT_EQ(testing::catalog_content((dir / "merged.db").string()), testing::catalog_content((dir / "single.db").string()));

  // Usage errors: exit 2 and what is wrong.
  const auto refused = [&](const std::string& command, int status, const std::string& text) {
    std::string message;
    EXPECT_EQ(run_command(command, &message, true), status) << command;
    EXPECT_NE(message.find(text), std::string::npos) << command << "\n" << message;
  };
  refused(ingest + "--db " + db("x.db") + " --shard 2/2", 2, "shard I must be below N");
  refused(ingest + "--db " + db("x.db") + " --shard 1/0", 2, "N must be at least 1");
  refused(ingest + "--db " + db("x.db") + " --shard half", 2, "expected I/N");
  refused(ingest + "--db " + db("x.db") + " --shard slurm", 2, "SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not both set");
  // Found while parsing, as other usage errors are: --json says so on stdout.
  out.clear();
  EXPECT_EQ(run_command(ingest + "--db " + db("x.db") + " --shard 3/2 --json", &out), 2);
  const auto failure = nlohmann::json::parse(out);
  EXPECT_EQ(failure["ok"], false);
  EXPECT_EQ(failure["error"], "--shard: \"3/2\": shard I must be below N (shards are numbered 0..1)");
  refused(binary_path() + " catalog merge --out " + db("m2.db") + " " + db("s0.db") + " " + db("s0.db"), 1,
          (dir / "s0.db").string() + ": is shard 0/2, which");
  refused(binary_path() + " catalog merge --out " + db("m2.db") + " " + db("s1.db"), 1, "shard(s) 0 of that ingest");
  refused(binary_path() + " catalog merge --help", 0, "--out");
}

}  // namespace
}  // namespace zsm
