#pragma once
// report.md from report.json (eval/evaluation_report.h, with "claims" from eval/paper_claims.h):
// the paper's layout — per condition a table like Figures 5 and 6 (Dist.(Source, Target),
// Dist.(Model, Target), the model's share with its 95 % interval, n), the shares of every other
// system, a table like Table 4 (L1 and PCK against the counterfactual ground truth), the Frechet
// distances, the per-target shares, and each paper claim in plain words beside its figure.
#include <string>

#include <nlohmann/json.hpp>

namespace zsm {

std::string report_markdown(const nlohmann::ordered_json& report, const std::string& model = "model");

}  // namespace zsm
