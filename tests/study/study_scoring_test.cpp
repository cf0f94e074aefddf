// Scoring a hand-made set of answers whose figures are known: orientation towards the model,
// attention-check exclusions, participant means, the CI and the paired t-test.
#include <gtest/gtest.h>

#include <cmath>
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
    "P6,1,zz9,3,3,,,,\n";  // not in the key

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
  const StudyScores s = score_study(key(), responses);
  EXPECT_EQ(s.participants, 5u);  // not P6: its one readable row names a stimulus not in the key
  EXPECT_EQ(s.included, 3u);
  EXPECT_EQ(s.excluded_attention, 1u);
  EXPECT_EQ(s.excluded_unchecked, 1u);  // P5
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
  // Arms: always 3 -> 3 for everyone.
  EXPECT_NEAR(s.factors[1].mean.mean, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.factors[1].vs_neutral.p, 1.0);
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
