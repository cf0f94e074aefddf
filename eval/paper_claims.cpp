#include "eval/paper_claims.h"

#include <cstdio>

namespace zsm {
namespace {

using json = nlohmann::ordered_json;

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * v);
  return b;
}
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

const json* find(const json& j, const std::vector<std::string>& path) {
  const json* p = &j;
  for (const auto& k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return p;
}

void share_claim(const json& report, const std::string& model, const std::string& cond, const std::string& metric,
                 double bound, std::vector<PaperClaim>& out) {
  PaperClaim c;
  c.condition = cond;
  c.figure = metric + " share";
  c.claim = "< " + pct(bound);
  const json* e = find(report, {"conditions", cond, "behaviour", model, metric, "share"});
  if (e && (*e)["value"].is_number()) {
    c.measured = true;
    c.value = (*e)["value"].get<double>();
    c.n = (*e)["n"].get<std::size_t>();
    c.holds = c.value < bound;
    c.sentence = (c.holds ? "Meets the paper's claim: " : "Falls short of the paper's claim: ") + std::string("the model's share of the ") +
                 metric + " distance for " + cond + " targets is " + pct(c.value) + " (n = " + std::to_string(c.n) +
                 " pairs), the paper claims below " + pct(bound) + ".";
  } else {
    c.sentence = "Not measured: no " + cond + " pairs with a share of the " + metric + " distance for " + model + ".";
  }
  const json* g = find(report, {"conditions", cond, "behaviour", "counterfactual", metric, "share"});
  if (g && (*g)["value"].is_number()) {
    c.ground_truth_value = (*g)["value"].get<double>();
    c.ground_truth_holds = *c.ground_truth_value < bound;
    c.sentence += " The counterfactual ground truth's own share is " + pct(*c.ground_truth_value) +
                  (c.ground_truth_holds ? "." : c.measured && !c.holds ? ": it misses the claim too." : ", which misses the claim.");
  }
  out.push_back(c);
}

}  // namespace

std::vector<PaperClaim> paper_claims(const json& report, const std::string& model) {
  std::vector<PaperClaim> out;
  for (const char* m : {"velocity", "acceleration", "jerk", "wrist_velocity", "wrist_acceleration", "wrist_jerk",
                        "bbox_perimeter"})
    share_claim(report, model, "seen", m, 0.30, out);
  for (const char* m : {"wrist_velocity", "wrist_acceleration", "wrist_jerk"}) share_claim(report, model, "seen", m, 0.22, out);
  for (const char* m : {"wrist_velocity", "wrist_acceleration", "wrist_jerk"}) share_claim(report, model, "unseen", m, 0.33, out);
  share_claim(report, model, "unseen", "bbox_perimeter", 0.30, out);

  // The full model as the ablations are measured (style from the same target segments), when there.
  std::string full = model;
  if (report.contains("systems"))
    for (const auto& s : report["systems"])
      if (s["name"] == kModelSampledStyle) full = kModelSampledStyle;
  const std::string full_words = full == model ? "the full model's " : "the full model's (its style from the ablations' target segments) ";
  if (report.contains("systems"))
    for (const auto& s : report["systems"]) {
      if (s["role"] != "ablation") continue;
      const std::string ab = s["name"];
      for (const char* cond : {"seen", "unseen"})
        for (const char* fig : {"l1", "pck"}) {
          PaperClaim c;
          c.condition = cond;
          c.figure = std::string(fig == std::string("l1") ? "L1" : "PCK") + " vs ablation " + ab;
          const json* me = find(report, {"conditions", cond, "accuracy", full, fig});
          const json* them = find(report, {"conditions", cond, "accuracy", ab, fig});
          if (me && them && (*me)["value"].is_number() && (*them)["value"].is_number()) {
            const double a = (*me)["value"].get<double>(), b = (*them)["value"].get<double>();
            const bool lower_better = fig == std::string("l1");
            c.measured = true;
            c.value = a;
            c.n = (*me)["n"].get<std::size_t>();
            c.holds = lower_better ? a < b : a > b;
            c.claim = std::string(lower_better ? "< " : "> ") + num(b) + " (" + ab + ")";
            c.sentence = std::string(c.holds ? "Meets the paper's claim: " : "Falls short of the paper's claim: ") +
                         "for " + cond + " targets " + full_words + (lower_better ? "L1 " : "PCK ") + num(a) + " is " +
                         (c.holds ? "" : "not ") + (lower_better ? "lower" : "higher") + " than " + ab + "'s " + num(b) +
                         " (n = " + std::to_string(c.n) + " pairs).";
          } else {
            c.claim = fig == std::string("l1") ? "lower than the ablation" : "higher than the ablation";
            c.sentence = "Not measured: no ground truth for " + std::string(cond) + " pairs of " + full + " and " + ab + ".";
          }
          out.push_back(c);
        }
    }
  return out;
}

json paper_claims_json(const std::vector<PaperClaim>& claims) {
  json out = json::array();
  for (const auto& c : claims)
    out.push_back({{"condition", c.condition},
                   {"figure", c.figure},
                   {"claim", c.claim},
                   {"measured", c.measured},
                   {"value", c.measured ? json(c.value) : json(nullptr)},
                   {"holds", c.measured ? json(c.holds) : json(nullptr)},
                   {"n", c.n},
                   {"ground_truth_value", c.ground_truth_value ? json(*c.ground_truth_value) : json(nullptr)},
                   {"ground_truth_holds", c.ground_truth_value ? json(c.ground_truth_holds) : json(nullptr)},
                   {"sentence", c.sentence}});
  return out;
}

}  // namespace zsm
