#pragma once
// Scoring a perceptual study (the paper's figures 8 and 10): the participants' answers joined with
// key.csv, each oriented so that higher means the Reference is closer to the model (model on B:
// the answer; model on A: 6 - answer), so 3 is "no closer to either" and 5 "the model, clearly".
//
// Attention checks (A and B the same video): passed when every answer given is 3; a check with no
// answer at all is not answered. A participant who fails one is excluded; so is one who answered no
// check (nothing shows they attended), and one who rated no transfer stimulus (answered the checks
// only); all three counted.
// Per factor, over the included participants: each participant's mean over their stimuli, the mean
// of those with its Student-t confidence interval, a one-sample t-test against 3, and paired t-tests
// between every two factors (on the participants' means; Holm-adjusted p over those of the 15
// tests that ran: a test needs two participants who rated both factors, and a figure the sample is
// too small for is NaN, null in the JSON and "-" in the text; study/likert_stats.h). The
// same figures once over all stimuli and once per condition of key.csv (seen / unseen targets, as
// the paper reports them), each from the participants' means over that condition's stimuli alone;
// attention checks decide inclusion for every condition alike.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "study/likert_stats.h"
#include "study/study_design.h"
#include "study/study_questions.h"

namespace zsm {

struct StudyResponse {
  std::string participant;
  std::string session;
  std::string stimulus;
  std::array<std::optional<int>, kStudyFactors.size()> answers;  // 1..5, empty when not answered
  std::string where;  // "<file>: line N", for messages
};

// The page's export: participant,session,stimulus,<the six factor keys> (header line, columns by
// name). Rows with an answer outside 1..5 or no participant or stimulus go to `problems`, and so
// does a file with no row at all. Throws
// InputError naming the file when it cannot be read or lacks a column.
std::vector<StudyResponse> read_study_responses(const std::string& path, std::vector<std::string>& problems);

// 1..5 oriented towards the model on `model_side` ('A' or 'B').
int oriented_score(int answer, char model_side);

struct FactorScore {
  std::string key, name;
  MeanInterval mean;         // over the included participants' means
  TTest vs_neutral;          // one-sample against 3
  std::size_t ratings = 0;   // answers that went in
};

struct FactorComparison {
  std::string a, b;  // factor keys
  TTest test;        // mean(a - b) over the participants
  double p_holm = 1;
};

// The figures over one set of stimuli (all of them, or one condition's).
struct StudyConditionScores {
  std::string condition;              // key.csv's condition; "" for stimuli without one
  std::size_t stimuli = 0;            // transfer stimuli of the key in the set
  std::size_t participants = 0;       // included participants who rated one of them
  std::vector<FactorScore> factors;   // in kStudyFactors order
  std::vector<FactorComparison> comparisons;  // every two factors, Holm within the set
};

struct StudyScores {
  double level = 0.95;
  std::size_t participants = 0, included = 0, excluded_attention = 0, excluded_unchecked = 0, excluded_unrated = 0;
  std::vector<std::string> excluded;  // "ID: failed check1-1" / "ID: answered no attention check"
  std::size_t responses = 0, responses_used = 0;
  std::vector<FactorScore> factors;   // over all stimuli, in kStudyFactors order
  std::vector<FactorComparison> comparisons;
  // Per condition, by name ("" last); empty when no transfer stimulus of the key has a condition.
  std::vector<StudyConditionScores> conditions;
  std::vector<std::string> problems;  // responses to an unknown stimulus, answered twice, ...
};

StudyScores score_study(const std::vector<StudyStimulus>& key, const std::vector<StudyResponse>& responses, double level = 0.95);

nlohmann::json study_scores_json(const StudyScores& scores);
std::string study_scores_text(const StudyScores& scores);

}  // namespace zsm
