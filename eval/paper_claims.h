#pragma once
// The paper's claims (section 4.1), checked against an evaluation report (eval/evaluation_report.h):
// - seen targets: the model's share of the distance to the target is below 30 % for every
//   behaviour-dynamics metric, and below 22 % for the wrists' velocity, acceleration and jerk;
// - unseen targets: below 33 % for the wrists' velocity, acceleration and jerk, and below 30 %
//   for the bounding-box perimeter;
// - the full model has a lower L1 and a higher PCK against the ground truth than each ablation
//   (Table 4), in each condition where there is ground truth. When the report has the system
//   kModelSampledStyle (the full model with its style taken as the ablations take theirs, from
//   evaluate's sample of the target's segments, not from the bank), that is the full model these
//   claims compare, so that a checkpoint given as its own ablation ties.
// A claim is judged on the point estimate; the interval is reported beside it. A claim whose
// figure is missing (no pairs in that condition, no ground truth) is listed as not measured.
// Where the report has the "counterfactual" system (the ground truth itself, eval/baseline_systems.h),
// each share claim also gives its share: what a model that reproduced the ground truth exactly
// would score: a claim the ground truth itself misses cannot be met by reproducing each interval's
// truth, only by departing from it.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zsm {

inline constexpr const char* kModelSampledStyle = "model_sampled_style";

struct PaperClaim {
  std::string condition;  // seen | unseen
  std::string figure;     // "velocity share", "L1 vs ablation no_text", ...
  std::string claim;      // "< 0.30", "< 0.0123 (the ablation's)"
  double value = 0;       // the model's figure
  bool measured = false;
  bool holds = false;
  std::size_t n = 0;
  std::optional<double> ground_truth_value;  // share claims: the counterfactual's own share
  bool ground_truth_holds = false;           // ... and whether it meets the claim
  // One sentence in plain words: what was measured and whether it meets the paper's claim.
  std::string sentence;
};

std::vector<PaperClaim> paper_claims(const nlohmann::ordered_json& report, const std::string& model = "model");
nlohmann::ordered_json paper_claims_json(const std::vector<PaperClaim>& claims);

}  // namespace zsm
