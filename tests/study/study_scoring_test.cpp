// Scoring a hand-made set of answers whose figures are known: orientation towards the model,
// attention-check exclusions, participant means, the CI and the paired t-test, overall and per
// condition (seen / unseen).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "study/study_scoring.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<StudyStimulus> key() {
  std::vector<StudyStimulus> k(3);
  k[0].id = "check1-1";
  k[0].attention = true;
  k[0].model_side = '-';
  k[1].id = "p01";
  k[1].model_side = 'A';
  k[2].id = "p02";
  k[2].model_side = 'B';
  for (auto& s : k) s.session = 1;
  return k;
}

// Columns: participant,session,stimulus, then overall and arms; the other four left empty.
const char* kResponses =
    "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n"
    "P1,1,check1-1,3,3,3,3,3,3\n"
    "P1,1,p01,1,3,,,,\n"   // model on A: 1 -> 5
    "P1,1,p02,4,3,,,,\n"   // model on B: 4 -> 4
    "P2,1,check1-1,3,3,3,3,3,3\n"
    "P2,1,p01,3,3,,,,\n"   // 3 -> 3
    "P2,1,p02,5,3,,,,\n"   // 5
    "P3,1,check1-1,3,3,3,3,3,3\n"
    "P3,1,p01,1,3,,,,\n"   // 5
    "P3,1,p02,5,3,,,,\n"   // 5
    "P3,1,p02,1,1,,,,\n"   // answered twice: ignored
    "P4,1,check1-1,3,2,3,3,3,3\n"  // failed the check
    "P4,1,p01,1,1,,,,\n"
    "P5,1,p01,1,1,,,,\n"   // answered no check
    "P6,1,p01,7,3,,,,\n"   // not an answer
    "P6,1,zz9,3,3,,,,\n"   // not in the key
    "P7,1,check1-1,,,,,,\n"  // a check left blank is no check answered
    "P7,1,p01,1,3,,,,\n"
    "P8,1,check1-1,3,3,3,3,3,3\n"  // passed the check, rated nothing
    "P8,1,p01,,,,,,\n";

TEST(StudyScoring, OrientsAnswersTowardsTheModel) {
  EXPECT_EQ(oriented_score(5, 'B'), 5);
  EXPECT_EQ(oriented_score(1, 'B'), 1);
  EXPECT_EQ(oriented_score(1, 'A'), 5);
  EXPECT_EQ(oriented_score(3, 'A'), 3);
  EXPECT_EQ(oriented_score(4, 'A'), 2);
}

TEST(StudyScoring, HandMadeAnswersGiveTheKnownFigures) {
  testing::TempDir dir("zsm_study_scoring");
  const std::string path = (dir / "responses.csv").string();
  std::ofstream(path) << kResponses;
  std::vector<std::string> problems;
  const auto responses = read_study_responses(path, problems);
  ASSERT_EQ(problems.size(), 1u);  // P6's 7
  EXPECT_NE(problems[0].find("line 15"), std::string::npos) << problems[0];
  {
    // A second file with the header alone: said, so that the scores are not taken as complete.
    const std::string header_only = (dir / "unsaved.csv").string();
    std::ofstream(header_only) << std::string(kResponses).substr(0, std::string(kResponses).find('\n') + 1);
    std::vector<std::string> more;
    EXPECT_TRUE(read_study_responses(header_only, more).empty());
    ASSERT_EQ(more.size(), 1u);
    EXPECT_EQ(more[0], header_only + ": no answers, only the header (is this the export of a finished session?)");
  }
  const StudyScores s = score_study(key(), responses);
  EXPECT_EQ(s.participants, 7u);  // not P6: its one readable row names a stimulus not in the key
  EXPECT_EQ(s.included, 3u);
  EXPECT_EQ(s.excluded_attention, 1u);
  EXPECT_EQ(s.excluded_unchecked, 2u);  // P5, P7
  EXPECT_EQ(s.excluded_unrated, 1u);    // P8
  EXPECT_NE(std::find(s.excluded.begin(), s.excluded.end(), "P8: rated no transfer stimulus (answered the attention checks only)"),
            s.excluded.end());
  ASSERT_EQ(s.problems.size(), 2u);     // the repeat and the unknown stimulus
  ASSERT_EQ(s.factors.size(), 6u);
  // Overall: participants' means 4.5, 4, 5.
  const FactorScore& overall = s.factors[0];
  EXPECT_EQ(overall.key, "overall_resemblance");
  EXPECT_EQ(overall.mean.n, 3u);
  EXPECT_EQ(overall.ratings, 6u);
  EXPECT_NEAR(overall.mean.mean, 4.5, 1e-12);
  EXPECT_NEAR(overall.mean.sd, 0.5, 1e-12);
  const double half = 4.302652729749464 * 0.5 / std::sqrt(3.0);
  EXPECT_NEAR(overall.mean.low, 4.5 - half, 1e-9);
  EXPECT_NEAR(overall.mean.high, 4.5 + half, 1e-9);
  // Arms: always 3 -> 3 for everyone: no spread, so no test against 3.
  EXPECT_NEAR(s.factors[1].mean.mean, 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.factors[1].vs_neutral.p));
  EXPECT_EQ(s.factors[2].mean.n, 0u);  // never answered
  // Overall - arms: differences 1.5, 1, 2 -> t = sqrt(27), df 2, p = 1 - t / sqrt(2 + t^2).
  ASSERT_EQ(s.comparisons.size(), 15u);
  const FactorComparison& c = s.comparisons[0];
  EXPECT_EQ(c.a, "overall_resemblance");
  EXPECT_EQ(c.b, "arms_gesturing");
  EXPECT_NEAR(c.test.mean_difference, 1.5, 1e-12);
  EXPECT_NEAR(c.test.t, std::sqrt(27.0), 1e-9);
  EXPECT_NEAR(c.test.p, 1 - std::sqrt(27.0) / std::sqrt(29.0), 1e-9);
  EXPECT_EQ(s.comparisons[1].test.n, 0u);  // overall vs body orientation: no pairs
  EXPECT_GE(c.p_holm, c.test.p);
}

// Two seen and two unseen stimuli (the model on A, then B, in each), an attention check of the
// seen condition; three participants who pass it. Overall resemblance, oriented:
//        p01 seen A  p02 seen B  p03 unseen A  p04 unseen B
//   P1   1 -> 5      4 -> 4      3 -> 3        2 -> 2
//   P2   2 -> 4      5 -> 5      4 -> 2        1 -> 1
//   P3   1 -> 5      3 -> 3      5 -> 1        3 -> 3
// Participants' means: seen 4.5, 4.5, 4 (mean 13/3, sd sqrt(1/12), t vs 3 = 8); unseen 2.5, 1.5, 2
// (mean 2, sd 0.5, t = -sqrt(12)); all four 3.5, 3, 3 (mean 19/6, sd sqrt(1/12), t = 1). Arms
// gesturing: always 3 (oriented 3). With 2 degrees of freedom, two-sided p = 1 - |t| / sqrt(2 + t^2).
std::vector<StudyStimulus> conditions_key() {
  std::vector<StudyStimulus> k(5);
  k[0].id = "check1-1";
  k[0].attention = true;
  k[0].model_side = '-';
  k[0].pair_info.condition = "seen";  // a check belongs to no condition's figures
  const char* ids[] = {"p01", "p02", "p03", "p04"};
  for (int i = 0; i < 4; ++i) {
    k[i + 1].id = ids[i];
    k[i + 1].model_side = i % 2 == 0 ? 'A' : 'B';
    k[i + 1].pair_info.condition = i < 2 ? "seen" : "unseen";
  }
  for (auto& s : k) s.session = 1;
  return k;
}

const char* kConditionResponses =
    "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n"
    "P1,1,check1-1,3,3,3,3,3,3\n"
    "P1,1,p01,1,3,,,,\n"
    "P1,1,p02,4,3,,,,\n"
    "P1,1,p03,3,3,,,,\n"
    "P1,1,p04,2,3,,,,\n"
    "P2,1,check1-1,3,3,3,3,3,3\n"
    "P2,1,p01,2,3,,,,\n"
    "P2,1,p02,5,3,,,,\n"
    "P2,1,p03,4,3,,,,\n"
    "P2,1,p04,1,3,,,,\n"
    "P3,1,check1-1,3,3,3,3,3,3\n"
    "P3,1,p01,1,3,,,,\n"
    "P3,1,p02,3,3,,,,\n"
    "P3,1,p03,5,3,,,,\n"
    "P3,1,p04,3,3,,,,\n"
    "P4,1,check1-1,1,3,3,3,3,3\n"  // fails the check: in no condition's figures either
    "P4,1,p01,1,1,,,,\n"
    "P4,1,p03,1,1,,,,\n";

double p_df2(double t) { return 1 - std::fabs(t) / std::sqrt(2 + t * t); }

StudyScores score_conditions(testing::TempDir& dir) {
  const std::string path = (dir / "responses.csv").string();
  std::ofstream(path) << kConditionResponses;
  std::vector<std::string> problems;
  const auto responses = read_study_responses(path, problems);
  EXPECT_TRUE(problems.empty());
  return score_study(conditions_key(), responses);
}

TEST(StudyScoring, EachConditionIsScoredOnItsOwnStimuli) {
  testing::TempDir dir("zsm_study_scoring_conditions");
  const StudyScores s = score_conditions(dir);
  EXPECT_EQ(s.included, 3u);
  EXPECT_EQ(s.excluded_attention, 1u);
  const double t_half = 4.302652729749464;  // Student t, 97.5%, 2 degrees of freedom
  // Over all stimuli.
  const FactorScore& all = s.factors[0];
  EXPECT_NEAR(all.mean.mean, 19.0 / 6, 1e-12);
  EXPECT_NEAR(all.mean.sd, std::sqrt(1.0 / 12), 1e-12);
  EXPECT_NEAR(all.vs_neutral.t, 1.0, 1e-9);
  EXPECT_NEAR(all.vs_neutral.p, p_df2(1.0), 1e-9);
  EXPECT_EQ(all.ratings, 12u);
  ASSERT_EQ(s.conditions.size(), 2u);
  // seen
  const StudyConditionScores& seen = s.conditions[0];
  EXPECT_EQ(seen.condition, "seen");
  EXPECT_EQ(seen.stimuli, 2u);
  EXPECT_EQ(seen.participants, 3u);
  ASSERT_EQ(seen.factors.size(), 6u);
  const FactorScore& so = seen.factors[0];
  EXPECT_EQ(so.mean.n, 3u);
  EXPECT_EQ(so.ratings, 6u);
  EXPECT_NEAR(so.mean.mean, 13.0 / 3, 1e-12);
  EXPECT_NEAR(so.mean.sd, std::sqrt(1.0 / 12), 1e-12);
  EXPECT_NEAR(so.mean.low, 13.0 / 3 - t_half * std::sqrt(1.0 / 12) / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(so.mean.high, 13.0 / 3 + t_half * std::sqrt(1.0 / 12) / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(so.vs_neutral.t, 8.0, 1e-9);
  EXPECT_NEAR(so.vs_neutral.p, p_df2(8.0), 1e-9);
  EXPECT_NEAR(seen.factors[1].mean.mean, 3.0, 1e-12);
  EXPECT_EQ(seen.factors[2].mean.n, 0u);
  // Overall - arms within seen: differences 1.5, 1.5, 1 -> mean 4/3, sd sqrt(1/12), t = 8.
  ASSERT_EQ(seen.comparisons.size(), 15u);
  EXPECT_EQ(seen.comparisons[0].a, "overall_resemblance");
  EXPECT_EQ(seen.comparisons[0].b, "arms_gesturing");
  EXPECT_NEAR(seen.comparisons[0].test.mean_difference, 4.0 / 3, 1e-12);
  EXPECT_NEAR(seen.comparisons[0].test.t, 8.0, 1e-9);
  EXPECT_NEAR(seen.comparisons[0].test.p, p_df2(8.0), 1e-9);
  // Arms' comparisons with the four factors no one rated are no tests (NaN), so Holm's family is
  // the one test that ran and its p stays as it is.
  EXPECT_NEAR(seen.comparisons[0].p_holm, p_df2(8.0), 1e-9);
  for (std::size_t i = 1; i < seen.comparisons.size(); ++i) {
    EXPECT_EQ(seen.comparisons[i].test.n, 0u) << seen.comparisons[i].a << " - " << seen.comparisons[i].b;
    EXPECT_TRUE(std::isnan(seen.comparisons[i].test.p));
    EXPECT_TRUE(std::isnan(seen.comparisons[i].p_holm));
  }
  // unseen
  const StudyConditionScores& unseen = s.conditions[1];
  EXPECT_EQ(unseen.condition, "unseen");
  EXPECT_EQ(unseen.stimuli, 2u);
  const FactorScore& uo = unseen.factors[0];
  EXPECT_NEAR(uo.mean.mean, 2.0, 1e-12);
  EXPECT_NEAR(uo.mean.sd, 0.5, 1e-12);
  EXPECT_NEAR(uo.mean.low, 2.0 - t_half * 0.5 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(uo.vs_neutral.t, -std::sqrt(12.0), 1e-9);
  EXPECT_NEAR(uo.vs_neutral.p, p_df2(std::sqrt(12.0)), 1e-9);
  EXPECT_NEAR(unseen.comparisons[0].test.mean_difference, -1.0, 1e-12);  // 2 - 3
}

TEST(StudyScoring, ConditionsAreInTheJsonAndTheText) {
  testing::TempDir dir("zsm_study_scoring_conditions_out");
  const StudyScores s = score_conditions(dir);
  const nlohmann::json j = study_scores_json(s);
  ASSERT_EQ(j["conditions"].size(), 2u);
  EXPECT_EQ(j["conditions"][0]["condition"], "seen");
  EXPECT_EQ(j["conditions"][0]["stimuli"], 2);
  EXPECT_EQ(j["conditions"][0]["participants"], 3);
  EXPECT_NEAR(j["conditions"][0]["factors"][0]["mean"].get<double>(), 13.0 / 3, 1e-12);
  EXPECT_NEAR(j["conditions"][0]["factors"][0]["vs_3"]["t"].get<double>(), 8.0, 1e-9);
  EXPECT_EQ(j["conditions"][0]["paired_t_tests"].size(), 15u);
  EXPECT_EQ(j["conditions"][1]["condition"], "unseen");
  EXPECT_NEAR(j["conditions"][1]["factors"][0]["mean"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j["factors"][0]["mean"].get<double>(), 19.0 / 6, 1e-12);  // all stimuli, as before
  // Body orientation was never rated: no mean, no interval, no test, written as null (not 0 or 1).
  const nlohmann::json& body = j["conditions"][0]["factors"][2];
  EXPECT_EQ(body["n"], 0);
  for (const char* key : {"mean", "sd", "ci_low", "ci_high"}) EXPECT_TRUE(body[key].is_null()) << key << ": " << body.dump();
  EXPECT_TRUE(body["vs_3"]["p"].is_null()) << body.dump();
  EXPECT_TRUE(j["conditions"][0]["paired_t_tests"][1]["p_holm"].is_null());
  const std::string text = study_scores_text(s);
  const auto seen = text.find("condition seen: 2 stimuli, rated by 3 of the included participants");
  const auto unseen = text.find("condition unseen: 2 stimuli");
  ASSERT_NE(seen, std::string::npos) << text;
  ASSERT_NE(unseen, std::string::npos) << text;
  EXPECT_LT(text.find("scores over all stimuli"), seen);
  EXPECT_NE(text.find("Overall resemblance     3   4.33", seen), std::string::npos) << text;
  EXPECT_NE(text.find("Overall resemblance     3   2.00", unseen), std::string::npos) << text;
  EXPECT_NE(text.find("Body orientation        0      -                  -        0          -", seen), std::string::npos) << text;
  EXPECT_NE(text.find("Holm over the condition's 1 test that ran", seen), std::string::npos) << text;
}

// One participant: the text gives a mean, but no interval or test ("-"), never a zero-width
// interval around the mean and a p of 1; Holm's family is empty.
TEST(StudyScoring, OneParticipantGivesAMeanWithoutAnInterval) {
  testing::TempDir dir("zsm_study_scoring_one");
  const std::string path = (dir / "responses.csv").string();
  std::ofstream(path) << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,"
                         "gesture_frequency,gesture_velocity\n"
                         "P1,1,check1-1,3,3,3,3,3,3\n"
                         "P1,1,p01,1,2,,,,\n";
  std::vector<std::string> problems;
  const StudyScores s = score_study(conditions_key(), read_study_responses(path, problems));
  ASSERT_TRUE(problems.empty());
  ASSERT_EQ(s.included, 1u);
  EXPECT_DOUBLE_EQ(s.comparisons[0].test.mean_difference, 1.0);  // 5 - 4
  EXPECT_TRUE(std::isnan(s.comparisons[0].p_holm));
  const std::string text = study_scores_text(s);
  EXPECT_NE(text.find("Overall resemblance     1   5.00                  -        1          -"), std::string::npos) << text;
  EXPECT_NE(text.find("Holm over the 0 tests that ran"), std::string::npos) << text;

  // Nobody left (P1's check answered 1): the text says so, with no table of dashes.
  std::ofstream(path) << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,"
                         "gesture_frequency,gesture_velocity\n"
                         "P1,1,check1-1,1,3,3,3,3,3\n";
  const std::string none = study_scores_text(score_study(conditions_key(), read_study_responses(path, problems)));
  EXPECT_NE(none.find("no participant left to score"), std::string::npos) << none;
  EXPECT_EQ(none.find("factor"), std::string::npos) << none;
  EXPECT_NE(text.find("overall_resemblance - arms_gesturing      diff  1.000  t        -  df   -  p        -  Holm        -"), std::string::npos)
      << text;
}

// A row whose session is not its stimulus' session in the key (answers of another study, or an
// edited file) is left out, said; a file without a column is a problem of that file, and the
// other files are scored.
TEST(StudyScoring, ARowOfAnotherSessionIsLeftOutSaid) {
  testing::TempDir dir("zsm_study_scoring_session");
  const std::string path = (dir / "responses.csv").string();
  std::string text = kConditionResponses;
  text += "P5,1,check1-1,3,3,3,3,3,3\nP5,2,p01,1,3,,,,\n";
  std::ofstream(path) << text;
  std::vector<std::string> problems;
  const StudyScores s = score_study(conditions_key(), read_study_responses(path, problems));
  ASSERT_TRUE(problems.empty());
  ASSERT_EQ(s.problems.size(), 1u);
  EXPECT_EQ(s.problems[0], path + ": line 21: stimulus p01 is in session 1 of the key, not 2: left out (another study's answers, or an "
                                  "edited file?)");
  EXPECT_EQ(s.included, 3u);  // P5 passed its check, but its one rating is the row left out: it rated nothing
  EXPECT_EQ(s.excluded_unrated, 1u);
  EXPECT_NEAR(s.factors[0].mean.mean, 19.0 / 6, 1e-12);  // P1-P3's figures, as without the row (P5 adds none)
  // A key without sessions (a hand-made one: the column is optional) checks none.
  std::vector<StudyStimulus> no_sessions = conditions_key();
  for (auto& k : no_sessions) k.session = 0;
  EXPECT_TRUE(score_study(no_sessions, read_study_responses(path, problems)).problems.empty());
}

TEST(StudyScoring, StimuliWithoutAConditionAreGroupedLastOrNotAtAll) {
  std::vector<StudyStimulus> k = conditions_key();
  k[3].pair_info.condition = k[4].pair_info.condition = "";
  testing::TempDir dir("zsm_study_scoring_no_condition");
  const std::string path = (dir / "responses.csv").string();
  std::ofstream(path) << kConditionResponses;
  std::vector<std::string> problems;
  const auto responses = read_study_responses(path, problems);
  const StudyScores mixed = score_study(k, responses);
  ASSERT_EQ(mixed.conditions.size(), 2u);
  EXPECT_EQ(mixed.conditions[0].condition, "seen");
  EXPECT_EQ(mixed.conditions[1].condition, "");
  EXPECT_NEAR(mixed.conditions[1].factors[0].mean.mean, 2.0, 1e-12);
  EXPECT_NE(study_scores_text(mixed).find("condition (none): 2 stimuli"), std::string::npos);
  for (auto& st : k) st.pair_info.condition.clear();
  const StudyScores none = score_study(k, responses);
  EXPECT_TRUE(none.conditions.empty());
  EXPECT_TRUE(study_scores_json(none)["conditions"].empty());
  EXPECT_EQ(study_scores_text(none).find("condition"), std::string::npos);
}

TEST(StudyScoring, ResponsesWithoutTheColumnsAreRefused) {
  testing::TempDir dir("zsm_study_scoring_bad");
  const std::string path = (dir / "r.csv").string();
  std::ofstream(path) << "participant,stimulus,overall_resemblance\nP1,p01,3\n";
  std::vector<std::string> problems;
  EXPECT_THROW(read_study_responses(path, problems), InputError);
  EXPECT_THROW(read_study_responses((dir / "none.csv").string(), problems), InputError);
}

}  // namespace
}  // namespace zsm
