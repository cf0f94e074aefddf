#include "eval/evaluation_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "eval/gnuplot_charts.h"
#include "eval/paper_claims.h"
#include "eval/report_markdown.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// Joints {3, 6}: joint 3 moves `speed` px per frame along x from (0, 0); joint 6 rests at (10, 20).
Array2D<double> moving(std::size_t T, double speed) {
  Array2D<double> p(T, 4);
  for (std::size_t t = 0; t < T; ++t) {
    p.at(t, 0) = speed * static_cast<double>(t);
    p.at(t, 1) = 10;
    p.at(t, 2) = 0;
    p.at(t, 3) = 20;
  }
  return p;
}

EvaluationInputs inputs(bool with_truth) {
  EvaluationInputs in;
  in.joints = {3, 6};
  in.fps = 15;
  for (const char* id : {"s1", "s2"}) {
    EvaluationCase c;
    c.source_interval = id;
    c.source_speaker = "a";
    c.target_speaker = "b";
    c.condition = TargetCondition::seen;
    c.source_pose = moving(20, 2.0);
    if (with_truth) c.ground_truth = moving(20, 1.0);
    in.cases.push_back(std::move(c));
  }
  in.speaker_segments["b"] = {{"b1", moving(16, 1.0), {}}, {"b2", moving(24, 1.0), {}}};
  return in;
}

std::vector<CasePoses> poses_of(const EvaluationInputs& in, double model_speed) {
  std::vector<CasePoses> out;
  for (const auto& c : in.cases) out.push_back({{"source", c.source_pose}, {"model", moving(c.source_pose.rows, model_speed)}});
  return out;
}

const std::vector<EvaluatedSystem> kSystems = {{"source", SystemRole::baseline}, {"model", SystemRole::model}};

TEST(EvaluationReport, SharesAndDistancesMatchHandComputation) {
  const auto in = inputs(true);
  EvaluationOptions o;
  o.resamples = 200;
  const auto r = evaluation_report(in, poses_of(in, 1.5), kSystems, o);
  // Mean velocity over the two joints: source (2 x 15 + 0) / 2 = 15 px/s, target 7.5, model 11.25.
  const auto& pair = r["pairs"][0];
  EXPECT_NEAR(pair["target_metrics"]["velocity"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(pair["systems"]["source"]["metrics"]["velocity"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(pair["systems"]["model"]["distance"]["velocity"].get<double>(), 3.75, 1e-9);
  const auto& v = r["conditions"]["seen"]["behaviour"]["model"]["velocity"];
  EXPECT_NEAR(v["source_distance"]["value"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(v["distance"]["value"].get<double>(), 3.75, 1e-9);
  EXPECT_NEAR(v["share"]["value"].get<double>(), 1.0 / 3, 1e-9);
  EXPECT_NEAR(v["ratio"]["value"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(v["share"]["n"].get<int>(), 2);
  EXPECT_EQ(r["conditions"]["seen"]["n"].get<int>(), 2);
  EXPECT_FALSE(r["conditions"].contains("unseen"));
  // L1 against the truth (speed 1): joint 3's x is off by 0.5 t, mean over t = 0..19 of 0.5 t = 4.75,
  // over 4 values (2 joints x 2 coordinates) = 1.1875.
  EXPECT_NEAR(r["conditions"]["seen"]["accuracy"]["model"]["l1"]["value"].get<double>(), 1.1875, 1e-9);
  EXPECT_NEAR(pair["systems"]["source"]["l1"].get<double>(), 2.375, 1e-9);
  EXPECT_EQ(r["targets"]["b"]["condition"], "seen");
}

TEST(EvaluationReport, ClaimsSayWhereTheModelFallsShort) {
  const auto in = inputs(false);
  EvaluationOptions o;
  o.resamples = 50;
  auto r = evaluation_report(in, poses_of(in, 1.5), kSystems, o);
  const auto claims = paper_claims(r);
  bool found = false;
  for (const auto& c : claims)
    if (c.condition == "seen" && c.figure == "velocity share") {
      found = true;
      EXPECT_TRUE(c.measured);
      EXPECT_FALSE(c.holds);  // 33 % is not below 30 %
      EXPECT_NE(c.sentence.find("Falls short"), std::string::npos) << c.sentence;
    } else if (c.condition == "unseen") {
      EXPECT_FALSE(c.measured);
    }
  EXPECT_TRUE(found);
  // A model nearer the target meets it: speed 1.1 -> distance 0.75, share 0.75 / 8.25.
  const auto better = paper_claims(evaluation_report(in, poses_of(in, 1.1), kSystems, o));
  EXPECT_TRUE(better.front().holds) << better.front().sentence;
  r["claims"] = paper_claims_json(claims);
  const std::string md = report_markdown(r);
  EXPECT_NE(md.find("**falls short of** < 30.0 %"), std::string::npos) << md;
  EXPECT_NE(md.find("33.3 %"), std::string::npos);
  EXPECT_NE(md.find("n = 2 pairs"), std::string::npos);
  EXPECT_NE(md.find("No unseen pairs"), std::string::npos);
}

TEST(EvaluationReport, ShareClaimsGiveTheGroundTruthsOwnShare) {
  const auto in = inputs(true);
  EvaluationOptions o;
  o.resamples = 50;
  // The truth moves at the target's speed (share 0); a "truth" at the source's speed scores 50 %.
  for (const double truth_speed : {1.0, 2.0}) {
    auto poses = poses_of(in, 1.5);
    for (auto& p : poses) p["counterfactual"] = moving(20, truth_speed);
    auto r = evaluation_report(in, poses, {kSystems[0], kSystems[1], {"counterfactual", SystemRole::baseline}}, o);
    const auto claims = paper_claims(r);
    const auto& v = claims.front();  // seen velocity share
    ASSERT_EQ(v.figure, "velocity share");
    ASSERT_TRUE(v.ground_truth_value.has_value()) << v.sentence;
    EXPECT_NEAR(*v.ground_truth_value, truth_speed == 1.0 ? 0.0 : 0.5, 1e-9);
    EXPECT_EQ(v.ground_truth_holds, truth_speed == 1.0);
    EXPECT_NE(v.sentence.find(truth_speed == 1.0 ? "ground truth's own share is 0.0 %." : "50.0 %: it misses the claim too"),
              std::string::npos)
        << v.sentence;
    for (const auto& c : claims) {  // the model meets the box's claim (29.8 %); at speed 2 the truth does not: no "too"
      if (truth_speed != 2.0 || c.figure != "bbox_perimeter share" || c.condition != "seen") continue;
      EXPECT_NE(c.sentence.find("Meets the paper's claim: the model's share of the bbox_perimeter distance for seen targets is 29.8 %"),
                std::string::npos)
          << c.sentence;
      EXPECT_NE(c.sentence.find("own share is 50.0 %, which misses the claim."), std::string::npos) << c.sentence;
    }
    r["claims"] = paper_claims_json(claims);
    EXPECT_EQ(r["claims"][0]["ground_truth_holds"], truth_speed == 1.0);
    const std::string md = report_markdown(r);
    // Measured: the seen velocity, wrist velocity (twice) and box shares (no acceleration: all
    // rest at constant speed; no unseen pairs). The model meets the box's (29.8 %); the truth all or none.
    EXPECT_NE(md.find("Of the 4 share claims, the model meets 1 (of 4 measured) and the counterfactual ground truth itself " +
                      std::string(truth_speed == 1.0 ? "4" : "0")),
              std::string::npos)
        << md;
  }
  // Without the counterfactual system the claims say nothing of it.
  const auto plain = paper_claims(evaluation_report(in, poses_of(in, 1.5), kSystems, o));
  EXPECT_FALSE(plain.front().ground_truth_value.has_value());
  EXPECT_EQ(plain.front().sentence.find("ground truth"), std::string::npos);
}

TEST(EvaluationReport, ChartScriptHasOneBarPairPerMetricAndGnuplotDrawsIt) {
  const auto in = inputs(false);
  EvaluationOptions o;
  o.resamples = 50;
  const auto r = evaluation_report(in, poses_of(in, 1.5), kSystems, o);
  const std::string gp = distance_chart_script(r, "seen", "x.png");
  EXPECT_NE(gp.find("velocity 66.66"), std::string::npos) << gp;  // source's share 2/3
  EXPECT_NE(gp.find("n = 2 pairs"), std::string::npos);
  EXPECT_TRUE(distance_chart_script(r, "unseen", "x.png").empty());
  testing::TempDir dir("zsm_charts");
  const auto missing = draw_distance_charts(r, dir.path().string(), "/nonexistent/gnuplot");
  EXPECT_TRUE(missing.files.empty());
  EXPECT_NE(missing.problem.find("not found"), std::string::npos);
  if (find_program("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed (scripts/setup.sh installs it)";
  const auto drawn = draw_distance_charts(r, dir.path().string());
  EXPECT_EQ(drawn.problem, "");
  ASSERT_EQ(drawn.files, std::vector<std::string>{"figure5_seen.png"});
  EXPECT_GT(std::filesystem::file_size(dir.path() / "figure5_seen.png"), 1000u);
  // The folder reused for a report without unseen pairs (or without gnuplot): no earlier chart is
  // left to pass for this report's.
  std::ofstream(dir.path() / "figure6_unseen.png") << "an earlier run's chart";
  std::ofstream(dir.path() / "figure6_unseen.gp") << "plot 1";
  EXPECT_EQ(draw_distance_charts(r, dir.path().string()).files, std::vector<std::string>{"figure5_seen.png"});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "figure6_unseen.png"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "figure6_unseen.gp"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / ".charts.pending"));  // drawn aside, then put in place
  // The script draws where it lies: its output is named relative to its folder.
  const fs::path moved = dir.path() / "moved";
  fs::create_directories(moved);
  fs::rename(dir.path() / "figure5_seen.gp", moved / "figure5_seen.gp");
  ASSERT_EQ(std::system(("cd " + moved.string() + " && " + find_program("gnuplot") + " figure5_seen.gp").c_str()), 0);
  EXPECT_TRUE(fs::exists(moved / "figure5_seen.png"));
  // A folder given relative to the working directory (as the main job gives out/evaluation).
  {
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path());
    const auto relative = draw_distance_charts(r, "relative/out");
    fs::current_path(cwd);
    EXPECT_EQ(relative.problem, "");
    EXPECT_TRUE(fs::exists(dir.path() / "relative" / "out" / "figure5_seen.png"));
  }
  // Without gnuplot the earlier charts go too: a report without charts, never with an earlier one's;
  // its own scripts are written, for gnuplot later.
  draw_distance_charts(r, dir.path().string(), "/nonexistent/gnuplot");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "figure5_seen.png"));
  std::ifstream gp_file(dir.path() / "figure5_seen.gp");
  const std::string written((std::istreambuf_iterator<char>(gp_file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, distance_chart_script(r, "seen", "figure5_seen.png"));
}

}  // namespace
}  // namespace zsm
