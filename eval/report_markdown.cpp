#include "eval/report_markdown.h"

#include <cstdio>
#include <sstream>

#include "core/json_text.h"

namespace zsm {
namespace {

using json = nlohmann::ordered_json;

std::string fixed(const json& v, const char* format) {
  if (!v.is_number()) return "-";
  char b[48];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}
std::string g4(const json& v) { return fixed(v, "%.4g"); }
std::string pct(const json& v) {
  if (!v.is_number()) return "-";
  return fixed(json(100 * v.get<double>()), "%.1f %%");
}
// "12.3 % [9.8, 15.0]"
std::string pct_ci(const json& e) {
  return pct(e["value"]) + " [" + fixed(e["low"].is_number() ? json(100 * e["low"].get<double>()) : json(), "%.1f") + ", " +
         fixed(e["high"].is_number() ? json(100 * e["high"].get<double>()) : json(), "%.1f") + "]";
}
std::string ci(const json& e) { return g4(e["value"]) + " [" + g4(e["low"]) + ", " + g4(e["high"]) + "]"; }

std::string claim_note(const json& report, const std::string& cond, const std::string& figure) {
  std::string out;
  if (!report.contains("claims")) return out;
  for (const auto& c : report["claims"])
    if (c["condition"] == cond && c["figure"] == figure && c["measured"] == true) {
      if (!out.empty()) out += "; ";
      out += (c["holds"] == true ? "meets " : "**falls short of** ") + c["claim"].get<std::string>();
    }
  return out;
}

}  // namespace

std::string report_markdown(const json& report, const std::string& model) {
  std::ostringstream md;
  md << "# Objective evaluation\n\n";
  if (report.contains("run")) {
    const auto& r = report["run"];
    for (const auto& [k, v] : r.items()) md << "- " << k << ": " << (v.is_string() ? v.get<std::string>() : json_text(v)) << "\n";
    md << "\n";
  }
  md << "Shares are Dist.(X, Target) / (Dist.(Source, Target) + Dist.(X, Target)) of the averaged distances, as the "
        "paper's Figures 5 and 6; brackets hold the bootstrap "
     << fixed(report["options"]["level"].is_number() ? json(100 * report["options"]["level"].get<double>()) : json(95), "%.0f")
     << " % interval over pairs (" << report["options"]["bootstrap_resamples"].dump() << " resamples, seed "
     << report["options"]["seed"].dump() << "). n is the number of (source interval, target speaker) pairs.\n\n";
  const auto& names = report["metrics"];
  for (const char* cond : {"seen", "unseen"}) {
    if (!report["conditions"].contains(cond)) {
      md << "## " << cond << " targets\n\nNo " << cond << " pairs were evaluated.\n\n";
      continue;
    }
    const auto& g = report["conditions"][cond];
    md << "## " << cond << " targets (n = " << g["n"].dump() << " pairs)\n\n";
    md << "### Behaviour dynamics (like Figure " << (std::string(cond) == "seen" ? "5" : "6") << ")\n\n";
    if (g["behaviour"].contains(model)) {
      md << "| metric | Dist.(Source, Target) | Dist.(" << model << ", Target) | " << model
         << " share [95 % CI] | ratio to source | n | paper's claim |\n|---|---|---|---|---|---|---|\n";
      for (const auto& m : names) {
        const auto& e = g["behaviour"][model][m.get<std::string>()];
        md << "| " << m.get<std::string>() << " | " << ci(e["source_distance"]) << " | " << ci(e["distance"]) << " | "
           << pct_ci(e["share"]) << " | " << g4(e["ratio"]["value"]) << " | " << e["share"]["n"].dump() << " | "
           << claim_note(report, cond, m.get<std::string>() + " share") << " |\n";
      }
      md << "\n";
    } else {
      md << "The model gave no poses for these pairs (see the failures below).\n\n";
    }
    md << "Share of every system (point estimate; lower is closer to the target's behaviour):\n\n| system |";
    for (const auto& m : names) md << " " << m.get<std::string>() << " |";
    md << " n |\n|---|";
    for (std::size_t i = 0; i < names.size(); ++i) md << "---|";
    md << "---|\n";
    for (const auto& [sys, per] : g["behaviour"].items()) {
      md << "| " << sys << " |";
      for (const auto& m : names) md << " " << pct(per[m.get<std::string>()]["share"]["value"]) << " |";
      md << " " << g["n"].dump() << " |\n";
    }
    md << "\n";
    if (g.contains("accuracy")) {
      md << "### Against the counterfactual ground truth (like Table 4)\n\n| system | L1 [95 % CI] | PCK (mean of "
            "0.1, 0.2) [95 % CI] | PCK@0.1 | PCK@0.2 | n |\n|---|---|---|---|---|---|\n";
      for (const auto& [sys, a] : g["accuracy"].items())
        md << "| " << sys << " | " << ci(a["l1"]) << " | " << ci(a["pck"]) << " | " << g4(a["pck_01"]["value"]) << " | "
           << g4(a["pck_02"]["value"]) << " | " << a["l1"]["n"].dump() << " |\n";
      md << "\n";
    } else {
      md << "No counterfactual ground truth for these pairs: no L1 or PCK.\n\n";
    }
    md << "### Frechet distance to the target's pose distribution (mean over pairs)\n\n| system | FD [95 % CI] | n "
          "|\n|---|---|---|\n";
    for (const auto& [sys, e] : g["frechet"].items()) md << "| " << sys << " | " << ci(e) << " | " << e["n"].dump() << " |\n";
    md << "\n";
  }
  md << "## Per target speaker: " << model << " share\n\n| target | condition | n |";
  for (const auto& m : names) md << " " << m.get<std::string>() << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < names.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [speaker, t] : report["targets"].items()) {
    md << "| " << speaker << " | " << t["condition"].get<std::string>() << " | " << t["n"].dump() << " |";
    for (const auto& m : names)
      md << " " << (t["behaviour"].contains(model) ? pct(t["behaviour"][model][m.get<std::string>()]["share"]["value"]) : "-")
         << " |";
    md << "\n";
  }
  if (report.contains("style_space")) {
    const auto& ss = report["style_space"];
    md << "\n## Style space (the bank)\n\nA segment's nearest speaker mean (cosine) is its own speaker's:";
    for (const auto& [cond, c] : ss["nearest_mean"].items())
      md << " " << cond << " " << pct(c["share"]) << " of " << c["segments"].dump() << " segments;";
    md << " Spearman correlation of mean-style distances with style-parameter distances: "
       << (ss["spearman"].is_number() ? fixed(ss["spearman"], "%.2f") + " over " + ss["speaker_pairs"].dump() + " speaker pairs"
                                      : std::string("- (no style parameters)"))
       << ".\n";
  }
  md << "\n## The paper's claims, as measured here\n\n";
  if (report.contains("claims")) {
    int shares = 0, model_meets = 0, truth_meets = 0, truth_measured = 0;
    for (const auto& c : report["claims"]) {
      if (!c.contains("ground_truth_holds") || !c["ground_truth_holds"].is_boolean()) continue;
      ++truth_measured;
      truth_meets += c["ground_truth_holds"] == true;
      if (c["measured"] == true) ++shares, model_meets += c["holds"] == true;
    }
    if (truth_measured > 0)
      md << "Of the " << truth_measured << " share claims, the model meets " << model_meets << " (of " << shares
         << " measured) and the counterfactual ground truth itself " << truth_meets
         << " (what a model that reproduced each pair's truth exactly would meet).\n\n";
    for (const auto& c : report["claims"]) md << "- " << c["sentence"].get<std::string>() << "\n";
  }
  md << "\n";
  if (report.contains("failures") && !report["failures"].empty()) {
    md << "## Pairs not evaluated\n\n";
    for (const auto& f : report["failures"]) md << "- " << f.get<std::string>() << "\n";
    md << "\n";
  }
  if (report.contains("charts")) {
    md << "## Charts\n\n";
    for (const auto& c : report["charts"]["files"]) md << "![" << c.get<std::string>() << "](" << c.get<std::string>() << ")\n\n";
    if (report["charts"].contains("note")) md << report["charts"]["note"].get<std::string>() << "\n";
  }
  return md.str();
}

}  // namespace zsm
