// zsm-pipeline corpus-floor: the L1 floor of a synthetic corpus' evaluation pairs
// (synth/counterfactual_floor.h), what the counterfactual claims of `evaluate` can be held to.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "model/model_config.h"
#include "synth/counterfactual_floor.h"

namespace zsm::cli {
namespace {

nlohmann::json figures_json(const synth::FloorFigures& f) {
  return {{"source_l1", f.source_l1}, {"redraw_l1", f.redraw_l1}, {"floor_l1", f.floor_l1}, {"floor_speed_ratio", f.floor_speed_ratio}};
}

}  // namespace

void add_corpus_floor_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "corpus-floor",
      "How close to a synthetic corpus' counterfactual ground truth any model can get from speech, text and\n"
      "an exact style: per evaluation pair, the median of N redraws of the generator's random draws (the floor\n"
      "under L1), one redraw (a perfect sampler) and the source's own gestures, as L1 in evaluate's units.\n"
      "Exit 1 when a pair could not be measured.");
  struct Args {
    std::string corpus, config = "cpu";
    int draws = 64;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--corpus", a->corpus, "A folder written by synth-corpus")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--config", a->config, "Model config (name or JSON file) whose joints are evaluated, as evaluate does")
      ->capture_default_str();
  cmd->add_option("--draws", a->draws, "Redraws per pair for the median")->capture_default_str()->check(CLI::Range(1, 4096));
  cmd->add_flag("--json", a->json, "Print the figures as JSON on stdout (per condition and per pair)");
  cmd->callback([a, &exit_status] {
    synth::CounterfactualFloorOptions o;
    o.joints = load_model_config(a->config).joints;
    o.draws = a->draws;
    const synth::CounterfactualFloor f = synth::counterfactual_floor(a->corpus, o);
    for (const auto& m : f.failures) log_error("corpus-floor: " + m);
    if (a->json) {
      nlohmann::json j = {{"corpus", a->corpus}, {"draws", a->draws}, {"joints", o.joints}, {"masked_joints", o.masked_joints}};
      nlohmann::json conditions = nlohmann::json::object(), pairs = nlohmann::json::array();
      for (const auto& c : f.conditions) conditions[c.condition] = {{"pairs", c.pairs}, {"mean", figures_json(c.mean)}};
      for (const auto& p : f.pairs)
        pairs.push_back({{"source_interval", p.source_interval},
                         {"source_speaker", p.source_speaker},
                         {"target_speaker", p.target_speaker},
                         {"condition", p.condition},
                         {"frames", p.frames},
                         {"reproduction_l1", p.reproduction_l1},
                         {"figures", figures_json(p.figures)}});
      j["conditions"] = conditions;
      j["pairs"] = pairs;
      j["failures"] = f.failures;
      j["ok"] = f.failures.empty() && !f.pairs.empty();  // as the exit status
      std::cout << json_text(j, 2) << '\n';
    } else {
      std::printf("%-8s %5s %10s %22s %22s %12s\n", "target", "pairs", "source L1", "floor L1 (x source)", "one redraw (x source)",
                  "floor speed");
      for (const auto& c : f.conditions) {
        const auto& m = c.mean;
        std::printf("%-8s %5zu %10.2f %15.2f (%.2fx) %15.2f (%.2fx) %11.2fx\n", c.condition.c_str(), c.pairs, m.source_l1,
                    m.floor_l1, m.floor_l1 / m.source_l1, m.redraw_l1, m.redraw_l1 / m.source_l1, m.floor_speed_ratio);
      }
      std::string masked;
      for (int j : o.masked_joints) masked += (masked.empty() ? "" : ", ") + std::to_string(j);
      std::printf("(median of %d redraws per pair; L1 in pose/normalize px over %s's joints less %s; floor speed: its mean\n"
                  " |frame difference| against the ground truth's)\n",
                  a->draws, a->config.c_str(), masked.c_str());
    }
    exit_status = f.failures.empty() && !f.pairs.empty() ? kExitOk : kExitFailures;
    if (f.pairs.empty() && f.failures.empty()) log_error("corpus-floor: " + a->corpus + ": counterfactuals.csv lists no pairs");
  });
}

}  // namespace zsm::cli
