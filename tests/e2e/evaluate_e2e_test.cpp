// `zsm-pipeline evaluate` end to end with the real binary: synth-corpus -> ingest -> train (the
// shared small config) -> a style bank -> evaluate on the corpus' own eval_pairs.csv; report.json's
// structure, one pair's figures against hand computation from the files, report.md and the
// charts, and the exit statuses and messages for bad pairs and a bank of another model.
//
// The banks are built with `zsm-pipeline style build`; a second model (another seed) gives the
// bank that does not match.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "storage/catalog.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "storage/style_bank.h"
#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> read_speaker_conditions(const fs::path& csv) {
  std::map<std::string, std::string> out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto f = split_csv_line(line);
    if (f.size() >= 2) out[f[0]] = f[1];
  }
  return out;
}

class EvaluateE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_evaluate_e2e");
    std::string out;
    const std::string bin = binary_path();
    ASSERT_EQ(run_command(bin + " -q synth-corpus --out " + corpus().string() +
                              " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 4 --no-audio-files --threads 2",
                          &out, true),
              0)
        << out;
    ASSERT_EQ(run_command(bin + " -q ingest " + corpus().string() + " --db " + db(), &out, true), 0) << out;
    write_small_model_config((dir_->path() / "tiny.json").string(), 16, 64, 1);
    for (const auto& [m, b, seed] : {std::tuple{model(), bank(), "3"}, std::tuple{other_model(), other_bank(), "4"}}) {
      ASSERT_EQ(run_command(bin + " -q train --db " + db() + " --threads 2 --config " + (dir_->path() / "tiny.json").string() +
                                " --out " + m + " --seed " + seed,
                            &out, true),
                0)
          << out;
      ASSERT_EQ(run_command(bin + " -q style build --db " + db() + " --model " + m + " --bank " + b + " --threads 2", &out, true), 0)
          << out;
    }
    // An ablation: the style encoder without text.
    ASSERT_EQ(run_command(bin + " -q train --db " + db() + " --threads 2 --config " + (dir_->path() / "tiny.json").string() +
                              " --out " + no_text_model() + " --seed 3 --style-modalities speech,pose",
                          &out, true),
              0)
        << out;
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path corpus() { return dir_->path() / "corpus"; }
  static std::string db() { return (dir_->path() / "catalog.db").string(); }
  static std::string model() { return (dir_->path() / "tiny.zsm").string(); }
  static std::string bank() { return (dir_->path() / "bank.zsb").string(); }
  static std::string other_model() { return (dir_->path() / "other.zsm").string(); }
  static std::string other_bank() { return (dir_->path() / "other.zsb").string(); }
  static std::string no_text_model() { return (dir_->path() / "no_text.zsm").string(); }
  static int evaluate(const std::string& args, std::string* out) {
    return run_command(binary_path() + " evaluate --db " + db() + " --model " + model() + " --threads 2 --bootstrap 200 " + args,
                       out, true);
  }
  static std::size_t pair_rows() {
    std::size_t rows = 0;
    std::ifstream in(corpus() / "manifests/eval_pairs.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) rows += !line.empty();
    return rows;
  }
  static TempDir* dir_;
};
TempDir* EvaluateE2e::dir_ = nullptr;

// Mean over frames and the given joints of |p[t+1] - p[t]| * 15 (px/s), from pose/normalize.
double hand_velocity(const Array2D<double>& pose, const std::vector<int>& joints, std::size_t frames) {
  double sum = 0;
  for (std::size_t t = 0; t + 1 < frames; ++t)
    for (int j : joints) {
      const double dx = pose.at(t + 1, static_cast<std::size_t>(j)) - pose.at(t, static_cast<std::size_t>(j));
      const double dy = pose.at(t + 1, static_cast<std::size_t>(52 + j)) - pose.at(t, static_cast<std::size_t>(52 + j));
      sum += std::hypot(dx, dy) * 15.0;
    }
  return sum / static_cast<double>((frames - 1) * joints.size());
}

TEST_F(EvaluateE2e, EvaluatesTheCorpusPairsAndMatchesHandComputation) {
  const fs::path out_dir = dir_->path() / "report";
  std::string out;
  const int rc = evaluate("--bank " + bank() + " --pairs " + (corpus() / "manifests/eval_pairs.csv").string() + " --out " +
                              out_dir.string() + " --baselines all --ablation no_text=" + no_text_model() + " --ablation self=" + model(),
                          &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("model's worst share"), std::string::npos) << out;
  EXPECT_NE(out.find("report.md"), std::string::npos) << out;
  const json r = json::parse(slurp(out_dir / "report.json"));

  // Every pair of the manifest, seen and unseen, with its ground truth.
  const std::size_t rows = pair_rows();
  ASSERT_GT(rows, 0u);
  ASSERT_EQ(r["pairs"].size(), rows);
  EXPECT_TRUE(r["failures"].empty()) << r["failures"].dump();
  std::set<std::string> names;
  for (const auto& s : r["systems"]) names.insert(s["name"]);
  EXPECT_EQ(names, (std::set<std::string>{"source", "target_mean_pose", "nearest_neighbour", "counterfactual", "model",
                                          "model_no_transfer", "model_sampled_style", "no_text", "self"}));
  EXPECT_EQ(r["systems"].back()["role"], "ablation");
  for (const auto& s : r["systems"])
    if (s["name"] == "counterfactual") {
      EXPECT_EQ(s["role"], "reference");
    }
  EXPECT_EQ(r["run"]["ablations"]["no_text"], no_text_model());
  std::size_t ablation_claims = 0;
  for (const auto& c : r["claims"]) {
    const std::string fig = c["figure"];
    if (fig.find("vs ablation no_text") == std::string::npos) continue;
    ++ablation_claims;
    EXPECT_EQ(c["measured"], true) << c.dump();
    // The claim is judged on the two systems' figures in the same report, the full model's style
    // taken as the ablation's is (from evaluate's sample of the target's segments).
    const std::string key = fig.rfind("L1", 0) == 0 ? "l1" : "pck";
    const double me = r["conditions"][c["condition"].get<std::string>()]["accuracy"]["model_sampled_style"][key]["value"];
    const double them = r["conditions"][c["condition"].get<std::string>()]["accuracy"]["no_text"][key]["value"];
    EXPECT_EQ(c["holds"].get<bool>(), key == "l1" ? me < them : me > them) << c.dump();
  }
  EXPECT_EQ(ablation_claims, 4u);  // L1 and PCK, seen and unseen
  // The model's own checkpoint as an ablation ties with the full model it is compared with: the
  // same figures, so no claim holds against it.
  for (const char* cond : {"seen", "unseen"})
    for (const char* key : {"l1", "pck"})
      EXPECT_EQ(r["conditions"][cond]["accuracy"]["self"][key]["value"].get<double>(),
                r["conditions"][cond]["accuracy"]["model_sampled_style"][key]["value"].get<double>())
          << cond << " " << key;
  std::size_t self_claims = 0;
  for (const auto& c : r["claims"])
    if (c["figure"].get<std::string>().find("vs ablation self") != std::string::npos) {
      ++self_claims;
      EXPECT_EQ(c["measured"], true) << c.dump();
      EXPECT_EQ(c["holds"], false) << c.dump();
    }
  EXPECT_EQ(self_claims, 4u);
  for (const char* cond : {"seen", "unseen"}) {
    ASSERT_TRUE(r["conditions"].contains(cond)) << cond;
    const auto& g = r["conditions"][cond];
    for (const auto& m : r["metrics"]) {
      const auto& e = g["behaviour"]["model"][m.get<std::string>()];
      ASSERT_TRUE(e["share"]["value"].is_number()) << m;
      EXPECT_LE(e["share"]["low"].get<double>(), e["share"]["value"].get<double>() + 1e-12);
      EXPECT_GE(e["share"]["high"].get<double>(), e["share"]["value"].get<double>() - 1e-12);
      EXPECT_NEAR(e["share"]["value"].get<double>(),
                  e["distance"]["value"].get<double>() /
                      (e["distance"]["value"].get<double>() + e["source_distance"]["value"].get<double>()),
                  1e-9);
    }
    EXPECT_TRUE(g["accuracy"]["model"]["pck"]["value"].is_number());
    EXPECT_EQ(g["accuracy"]["model"]["l1"]["n"], g["n"]);
    // The ground truth as a system: L1 0, PCK 1, and its shares beside each share claim.
    EXPECT_EQ(g["accuracy"]["counterfactual"]["l1"]["value"].get<double>(), 0.0);
    EXPECT_EQ(g["accuracy"]["counterfactual"]["pck"]["value"].get<double>(), 1.0);
  }
  std::size_t share_claims = 0;
  for (const auto& c : r["claims"]) {
    const std::string fig = c["figure"];
    if (fig.size() < 6 || fig.substr(fig.size() - 6) != " share") continue;
    ++share_claims;
    const auto& e = r["conditions"][c["condition"].get<std::string>()]["behaviour"]["counterfactual"][fig.substr(0, fig.size() - 6)];
    EXPECT_EQ(c["ground_truth_value"].get<double>(), e["share"]["value"].get<double>()) << c.dump();
  }
  EXPECT_EQ(share_claims, 14u);
  EXPECT_NE(slurp(out_dir / "report.md").find("the counterfactual ground truth itself"), std::string::npos);

  // One pair by hand: the source's velocity, and its L1 to the counterfactual, from the files.
  const auto& pair = r["pairs"][0];
  const std::string source = pair["source_interval"], target = pair["target_speaker"];
  const std::size_t T = pair["frames"];
  const std::vector<int> joints = r["options"]["joints"];
  const Catalog catalog = Catalog::open_read_only(db());
  std::string source_file;
  for (const auto& iv : catalog.intervals())
    if (iv.interval_id == source) source_file = catalog.resolve_path(iv.path);
  const PatsInterval src = read_pats_interval(source_file, {"pose/normalize"});
  // The model's inputs hold poses as float: agreement to float precision.
  const double v = hand_velocity(*src.pose_normalize, joints, T);
  EXPECT_NEAR(pair["systems"]["source"]["metrics"]["velocity"].get<double>(), v, 1e-6 * v);
  const PatsInterval gt = read_pats_interval((corpus() / "counterfactuals" / (source + "__" + target + ".h5")).string(), {"pose/normalize"});
  double l1 = 0;
  std::size_t count = 0;
  for (std::size_t t = 0; t < T; ++t)
    for (int j : joints) {
      if (j == 0 || j == 7 || j == 8 || j == 9) continue;  // Mix-StAGE's mask
      for (int c : {j, 52 + j}) {
        l1 += std::abs(src.pose_normalize->at(t, static_cast<std::size_t>(c)) - gt.pose_normalize->at(t, static_cast<std::size_t>(c)));
        ++count;
      }
    }
  EXPECT_NEAR(pair["systems"]["source"]["l1"].get<double>(), l1 / static_cast<double>(count), 1e-4);
  // The pair's distance is |metric(model) - metric(target)|.
  EXPECT_NEAR(pair["systems"]["model"]["distance"]["jerk"].get<double>(),
              std::abs(pair["systems"]["model"]["metrics"]["jerk"].get<double>() - pair["target_metrics"]["jerk"].get<double>()), 1e-9);

  // The bank's style space: every vector counted once, under its speaker's condition; the corpus'
  // style parameters give the correlation over every pair of the bank's speakers.
  const StyleBank b = StyleBank::open_read_only(bank());
  std::size_t counted = 0;
  for (const auto& [cond, c] : r["style_space"]["nearest_mean"].items()) {
    EXPECT_TRUE(cond == "seen" || cond == "unseen") << cond;
    EXPECT_LE(c["own"].get<std::size_t>(), c["segments"].get<std::size_t>());
    counted += c["segments"].get<std::size_t>();
  }
  EXPECT_EQ(counted, b.vector_count());
  const std::size_t n = b.speakers().size();
  EXPECT_EQ(r["style_space"]["speaker_pairs"].get<std::size_t>(), n * (n - 1) / 2);
  EXPECT_TRUE(r["style_space"]["spearman"].is_number()) << r["style_space"].dump();

  const std::string md = slurp(out_dir / "report.md");
  EXPECT_NE(md.find("## Style space (the bank)"), std::string::npos);
  EXPECT_NE(md.find("## seen targets (n = "), std::string::npos);
  EXPECT_NE(md.find("Against the counterfactual ground truth"), std::string::npos);
  EXPECT_NE(md.find("The paper's claims, as measured here"), std::string::npos);
  EXPECT_EQ(r["charts"]["files"], json::array({"figure5_seen.png", "figure6_unseen.png"})) << r["charts"].dump();
  EXPECT_GT(fs::file_size(out_dir / "figure5_seen.png"), 1000u);
}

TEST_F(EvaluateE2e, BadPairsAreReportedOneByOneAndTheRestEvaluated) {
  const fs::path out_dir = dir_->path() / "bad";
  std::string first_good, second_good;
  {
    std::ifstream in(corpus() / "manifests/eval_pairs.csv");
    std::string line;
    std::getline(in, line);
    std::getline(in, first_good);
    std::getline(in, second_good);
  }
  const auto f = split_csv_line(first_good), g = split_csv_line(second_good);
  // A train-split interval of a seen (trained) speaker as a source.
  std::string train_source;
  const Catalog catalog = Catalog::open_read_only(db());
  for (const auto& iv : catalog.intervals())
    if (iv.split == "train" && iv.speaker == f[1]) train_source = iv.interval_id;
  ASSERT_FALSE(train_source.empty());
  const fs::path pairs = dir_->path() / "bad_pairs.csv";
  std::ofstream(pairs) << "source_interval,target_speaker,condition\n"
                       << f[0] << "," << f[2] << "," << f[3] << "\n"
                       << "999999," << f[2] << ",seen\n"
                       << f[0] << ",nobody,unseen\n"
                       << train_source << "," << f[2] << ",seen\n"
                       << g[0] << "," << g[2] << "," << (g[3] == "seen" ? "unseen" : "seen") << "\n";  // seen means trained on
  std::string out;
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + out_dir.string() + " --baselines none", &out), 1)
      << out;
  const json r = json::parse(slurp(out_dir / "report.json"));
  ASSERT_EQ(r["pairs"].size(), 1u);
  EXPECT_EQ(r["pairs"][0]["source_interval"], f[0]);
  ASSERT_EQ(r["failures"].size(), 4u) << r["failures"].dump();
  const std::string all = r["failures"].dump();
  EXPECT_NE(all.find("(seen means trained on)"), std::string::npos) << all;
  EXPECT_NE(all.find("no source interval \\\"999999\\\""), std::string::npos) << all;
  EXPECT_NE(all.find("nobody"), std::string::npos) << all;
  EXPECT_NE(all.find("never training material"), std::string::npos) << all;
  EXPECT_NE(out.find("999999"), std::string::npos) << out;  // said on stderr too
  // Rerun into that folder with no pair left to evaluate: nothing was evaluated, so the earlier
  // report and its charts stay as they were (not replaced by an empty report).
  ASSERT_TRUE(fs::exists(out_dir / "figure5_seen.png"));
  const std::string earlier_report = slurp(out_dir / "report.json"), earlier_md = slurp(out_dir / "report.md");
  const fs::path all_bad = dir_->path() / "all_bad_pairs.csv";
  std::ofstream(all_bad) << "source_interval,target_speaker,condition\n999999," << f[2] << ",seen\n";
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + all_bad.string() + " --out " + out_dir.string() + " --baselines none", &out), 1)
      << out;
  EXPECT_NE(out.find("the earlier report in " + out_dir.string() + " is left as it was"), std::string::npos) << out;
  EXPECT_NE(out.find("no pair evaluated: the earlier report " + (out_dir / "report.md").string() + " is not this run's"), std::string::npos)
      << out;  // stdout: no headline of the earlier report passed off as this run's
  EXPECT_EQ(slurp(out_dir / "report.json"), earlier_report);
  EXPECT_EQ(slurp(out_dir / "report.md"), earlier_md);
  EXPECT_TRUE(fs::exists(out_dir / "figure5_seen.png"));
  EXPECT_TRUE(fs::exists(out_dir / "figure5_seen.gp"));
  // Into a new folder, the empty report is written: it lists why.
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + all_bad.string() + " --out " + (dir_->path() / "nothing").string() +
                         " --baselines none",
                     &out),
            1)
      << out;
  EXPECT_NE(slurp(dir_->path() / "nothing" / "report.json").find("999999"), std::string::npos);

  // A bank of another model: one message per pair, the baselines still measured, exit 1.
  const std::string other = other_bank();
  const fs::path out2 = dir_->path() / "other_report";
  EXPECT_EQ(evaluate("--bank " + other + " --pairs " + (corpus() / "manifests/eval_pairs.csv").string() + " --out " + out2.string(), &out), 1)
      << out;
  const json r2 = json::parse(slurp(out2 / "report.json"));
  EXPECT_EQ(r2["pairs"].size(), pair_rows());
  EXPECT_FALSE(r2["pairs"][0]["systems"].contains("model"));
  EXPECT_TRUE(r2["pairs"][0]["systems"].contains("nearest_neighbour"));
  EXPECT_EQ(r2["failures"].size(), r2["pairs"].size() + 1) << r2["failures"].dump();  // the bank, then each pair

  // gnuplot missing: the report is written, the charts are not, exit 1.
  const fs::path out3 = dir_->path() / "no_gnuplot";
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + (corpus() / "manifests/eval_pairs.csv").string() + " --out " + out3.string() +
                         " --baselines none --gnuplot /nonexistent/gnuplot",
                     &out),
            1)
      << out;
  EXPECT_NE(out.find("charts not drawn"), std::string::npos) << out;
  EXPECT_NE(out.find("gnuplot figure5_seen.gp figure6_unseen.gp` draws them"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(out3 / "report.md"));
  EXPECT_FALSE(fs::exists(out3 / "figure5_seen.png"));
  EXPECT_TRUE(fs::exists(out3 / "figure5_seen.gp"));  // this report's scripts, for gnuplot later

  // Every interval of an unseen target is a source of another pair: the target has no reference
  // left, and the message says why (not "no readable segment").
  {
    std::string unseen_target;
    std::ifstream in(corpus() / "manifests/eval_pairs.csv");
    for (std::string line; std::getline(in, line);)
      if (const auto row = split_csv_line(line); row.size() > 3 && row[3] == "unseen") unseen_target = row[2];
    ASSERT_FALSE(unseen_target.empty());
    const fs::path own = dir_->path() / "sources_are_the_target.csv";
    std::ofstream rows(own);
    rows << "source_interval,target_speaker,condition\n" << f[0] << "," << unseen_target << ",unseen\n";
    for (const auto& iv : Catalog::open_read_only(db()).intervals())
      if (iv.speaker == unseen_target) rows << iv.interval_id << "," << f[2] << "," << f[3] << "\n";
    rows.close();
    EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + own.string() + " --out " + (dir_->path() / "own").string() + " --baselines none",
                       &out),
              1)
        << out;
    EXPECT_NE(out.find("target speaker \"" + unseen_target + "\" has no segment with text to be its reference"), std::string::npos)
        << out;
  }

  // A ground truth holding NaN or a value beyond float32 fails its pair, naming the file and the
  // place: the NaN pair would otherwise drop out of the means unsaid, the other be its L1.
  {
    const fs::path bad_truths = dir_->path() / "bad_truths";
    fs::create_directories(bad_truths);
    const fs::path nan_h5 = bad_truths / "nan.h5", huge_h5 = bad_truths / "huge.h5";
    auto truth = read_pats_interval((corpus() / ("counterfactuals/" + f[0] + "__" + f[2] + ".h5")).string());
    truth.pose_normalize->at(2, 5) = std::nan("");
    write_pats_interval(nan_h5.string(), truth);
    truth.pose_normalize->at(2, 5) = 1e300;
    write_pats_interval(huge_h5.string(), truth);
    const fs::path index = bad_truths / "counterfactuals.csv", two = bad_truths / "pairs.csv";
    std::ofstream(index) << "source_interval,target_speaker,file\n" << f[0] << "," << f[2] << "," << nan_h5.string() << "\n"
                         << g[0] << "," << g[2] << "," << huge_h5.string() << "\n";
    std::ofstream(two) << "source_interval,target_speaker,condition\n" << f[0] << "," << f[2] << "," << f[3] << "\n"
                       << g[0] << "," << g[2] << "," << g[3] << "\n";
    EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + two.string() + " --out " + (bad_truths / "report").string() +
                           " --baselines none --counterfactuals " + index.string(),
                       &out),
              1)
        << out;
    EXPECT_NE(out.find(nan_h5.string() + ": pose/normalize has 1 NaN or infinite value (first at row 2, column 5)"), std::string::npos)
        << out;
    EXPECT_NE(out.find(huge_h5.string() + ": pose/normalize has 1 value beyond float32's range"), std::string::npos) << out;
  }

  // A pair without ground truth: every system is measured on the same pairs, so the counterfactual
  // is left out rather than measured on some of them.
  {
    const fs::path partial = dir_->path() / "partial_truths";
    fs::create_directories(partial);
    const fs::path index = partial / "counterfactuals.csv", two = partial / "pairs.csv";
    std::ofstream(index) << "source_interval,target_speaker,file\n" << f[0] << "," << f[2] << ","
                         << (corpus() / ("counterfactuals/" + f[0] + "__" + f[2] + ".h5")).string() << "\n";
    std::ofstream(two) << "source_interval,target_speaker,condition\n" << f[0] << "," << f[2] << "," << f[3] << "\n"
                       << g[0] << "," << g[2] << "," << g[3] << "\n";
    EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + two.string() + " --out " + (partial / "report").string() +
                           " --baselines all --counterfactuals " + index.string(),
                       &out),
              0)
        << out;
    const json rp = json::parse(slurp(partial / "report" / "report.json"));
    ASSERT_EQ(rp["pairs"].size(), 2u);
    for (const auto& s : rp["systems"]) EXPECT_NE(s["name"], "counterfactual");
    for (const auto& c : rp["claims"]) EXPECT_TRUE(c["ground_truth_value"].is_null()) << c.dump();
  }

  // A target whose files do not read (here a --corpus-root where the corpus is not): the message
  // names the first file and why, not only "no readable segment".
  {
    const fs::path empty_root = dir_->path() / "empty_root";
    fs::create_directories(empty_root);
    EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + (dir_->path() / "empty_root_report").string() +
                           " --baselines none --corpus-root " + empty_root.string(),
                       &out),
              1)
        << out;
    EXPECT_NE(out.find("of its files did not read; the first: " + empty_root.string()), std::string::npos) << out;
  }

  // A --counterfactuals file that is not there is an error, not an evaluation without L1 and PCK;
  // an --out that is a file is said as the user's problem, not an internal error.
  const fs::path out5 = dir_->path() / "no_counterfactuals";
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + out5.string() + " --baselines none --counterfactuals " +
                         (dir_->path() / "typo.csv").string(),
                     &out),
            1)
      << out;
  EXPECT_NE(out.find("typo.csv: --counterfactuals: no such file"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out5 / "report.json"));
  // One that lists nothing: the evaluation runs without L1 and PCK, and says so (exit 1).
  const fs::path header_only = dir_->path() / "header_only.csv";
  std::ofstream(header_only) << "source_interval,target_speaker,file\n";
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + (dir_->path() / "no_truths").string() +
                         " --baselines none --counterfactuals " + header_only.string(),
                     &out),
            1)
      << out;
  EXPECT_NE(out.find(header_only.string() + ": --counterfactuals lists no counterfactual: no L1 or PCK"), std::string::npos) << out;
  // So is a --speakers-manifest that is not there, or that says neither seen nor unseen.
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + out5.string() + " --baselines none --speakers-manifest " +
                         (dir_->path() / "typo_speakers.csv").string(),
                     &out),
            1)
      << out;
  EXPECT_NE(out.find("typo_speakers.csv: --speakers-manifest: no such file"), std::string::npos) << out;
  const fs::path bogus = dir_->path() / "bogus_speakers.csv";
  std::ofstream(bogus) << "speaker,condition\n" << f[2] << ",bogus\n";
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + out5.string() + " --baselines none --speakers-manifest " +
                         bogus.string(),
                     &out),
            1)
      << out;
  EXPECT_NE(out.find(bogus.string() + ": line 2: condition \"bogus\" is not seen or unseen"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out5 / "report.json"));
  EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + pairs.string() + " --baselines none", &out), 1) << out;
  EXPECT_NE(out.find("--out: is a file; give a folder for the report"), std::string::npos) << out;

  // An ablation named like one of evaluate's systems, or two of one name, would file one system's
  // results under another's: a usage error, before anything is computed.
  for (const std::string& clash : {"--ablation model=" + no_text_model(), "--ablation x=" + no_text_model() + " --ablation x=" + no_text_model()}) {
    const fs::path out4 = dir_->path() / "clash";
    EXPECT_EQ(evaluate("--bank " + bank() + " --pairs " + pairs.string() + " --out " + out4.string() + " " + clash, &out), 2) << out;
    EXPECT_NE(out.find("--ablation"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(out4 / "report.json"));
  }
  // Too few resamples for a 95 % interval, and a seed no unsigned number is: usage errors.
  const std::string base = binary_path() + " evaluate --db " + db() + " --model " + model() + " --bank " + bank() + " --pairs " +
                           pairs.string() + " --out " + (dir_->path() / "few").string();
  EXPECT_EQ(run_command(base + " --bootstrap 2", &out, true), 2) << out;
  EXPECT_NE(out.find("--bootstrap: needs a whole number of at least 100 (fewer resamples cannot place the ends of a 95 % interval)"),
            std::string::npos)
      << out;
  EXPECT_EQ(run_command(base + " --seed -1", &out, true), 2) << out;
  EXPECT_NE(out.find("needs a whole number from 0 to 18446744073709551615, got \"-1\""), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_->path() / "few"));
}

// The default synthetic corpus' evaluation pairs (data_manifests/synthetic-default/eval_pairs.csv)
// take their sources from the test split only, which train never reads (it trains on train and
// dev): the split keeps evaluation and training apart.
TEST(EvaluationPairsManifest, DefaultCorpusSourcesAreTestIntervalsOfSeenSpeakers) {
  TempDir dir("zsm_eval_pairs_manifest");
  std::string out;
  ASSERT_EQ(run_command(binary_path() + " -q synth-corpus --out " + dir.str() + " --manifests-only", &out, true), 0) << out;
  const auto intervals = read_intervals_csv((dir / "cmu_intervals_df.csv").string());
  std::map<std::string, std::string> split;
  for (const auto& row : intervals.rows) split[row.interval_id] = row.split;
  const auto conditions = read_speaker_conditions(dir / "manifests/speakers.csv");
  const fs::path shipped = fs::path(source_dir()) / "data_manifests" / "synthetic-default" / "eval_pairs.csv";
  std::ifstream in(shipped);
  std::string line;
  std::getline(in, line);
  std::size_t n = 0;
  std::set<std::string> target_conditions;
  while (std::getline(in, line)) {
    const auto f = split_csv_line(line);
    ASSERT_GE(f.size(), 4u);
    EXPECT_EQ(split.at(f[0]), "test") << f[0];
    EXPECT_EQ(conditions.at(f[1]), "seen") << f[1];
    EXPECT_EQ(conditions.at(f[2]), f[3]) << line;
    target_conditions.insert(f[3]);
    ++n;
  }
  EXPECT_GT(n, 0u);
  EXPECT_EQ(target_conditions, (std::set<std::string>{"seen", "unseen"}));
}

}  // namespace
}  // namespace zsm::testing
