// zsm-pipeline evaluate: the paper's objective evaluation (section 4.1) on any catalogued corpus:
// the model, its baselines and ablations on the (source interval, target speaker) pairs of
// PAIRS.csv, reported per pair, per target speaker and per condition, with bootstrap intervals,
// L1/PCK against the counterfactual ground truth where the corpus has it (the synthetic corpus'
// counterfactuals.csv), report.json, report.md and gnuplot charts like Figures 5 and 6.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "eval/baseline_systems.h"
#include "eval/evaluation_pairs_csv.h"
#include "eval/evaluation_report.h"
#include "eval/gnuplot_charts.h"
#include "eval/paper_claims.h"
#include "eval/report_markdown.h"
#include "eval/style_space.h"
#include "model/style_modalities.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "nodes/bank_style_resolver.h"
#include "pipeline/evaluation_loader.h"
#include "pipeline/model_pose_systems.h"
#include "storage/catalog.h"
#include "storage/speakers_manifest.h"
#include "storage/style_bank.h"

namespace zsm::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct EvaluateArgs {
  std::string db, bank, model, pairs, out, baselines = "all", corpus_root, counterfactuals, speakers_manifest;
  std::string gnuplot = "gnuplot";
  std::vector<std::string> ablations;
  int threads = 0, resamples = 1000;
  std::uint64_t seed = 1;
  std::size_t max_target_segments = 64, batch_windows = 32;
  bool json_out = false;
};

// speaker -> condition from a speakers.csv (speaker,condition); empty when the file is missing.
std::string fmt(const json& v, const char* format = "%.4g") {
  if (!v.is_number()) return "-";
  char b[48];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}

// The headline: per condition the model's worst share, L1 and PCK against the ground truth.
std::string headline(const json& report, const std::string& out_dir) {
  std::string s;
  for (const auto& [cond, g] : report["conditions"].items()) {
    s += cond + " targets (n = " + g["n"].dump() + " pairs):";
    if (g["behaviour"].contains("model")) {
      double worst = -1;
      std::string metric;
      for (const auto& [m, e] : g["behaviour"]["model"].items())
        if (e["share"]["value"].is_number() && e["share"]["value"].get<double>() > worst)
          worst = e["share"]["value"].get<double>(), metric = m;
      s += " model's worst share " + fmt(json(100 * worst), "%.1f") + " % (" + metric + ")";
    }
    s += "\n";
    if (g.contains("accuracy")) {
      s += "  system                  L1        PCK\n";
      for (const auto& [sys, a] : g["accuracy"].items()) {
        char line[160];
        std::snprintf(line, sizeof line, "  %-22s %-9s %-9s\n", sys.c_str(), fmt(a["l1"]["value"]).c_str(),
                      fmt(a["pck"]["value"]).c_str());
        s += line;
      }
    }
  }
  return s + "report: " + (fs::path(out_dir) / "report.md").string() + "\n";
}

int run_evaluate(const EvaluateArgs& a) {
  std::vector<std::pair<std::string, std::string>> ablations;
  for (const auto& spec : a.ablations) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw CLI::ValidationError("--ablation", "\"" + spec + "\" is not NAME=MODEL (e.g. no_text=models/no_text.zsm)");
    const std::string name = spec.substr(0, eq);
    // The report keys every system by its name: a clash would put one system's results under another's.
    static const std::set<std::string> kSystemNames = {"model", "model_no_transfer", kModelSampledStyle, "source", "target_mean_pose",
                                                       "nearest_neighbour", "counterfactual"};
    if (kSystemNames.count(name) != 0)
      throw CLI::ValidationError("--ablation", "\"" + name + "\" is the name of one of evaluate's own systems; name the ablation otherwise (e.g. no_text)");
    for (const auto& [other, path] : ablations)
      if (other == name) throw CLI::ValidationError("--ablation", "\"" + name + "\" is given twice; give each ablation its own name");
    ablations.emplace_back(name, spec.substr(eq + 1));
  }
  if (a.baselines != "all" && a.baselines != "none")
    throw CLI::ValidationError("--baselines", "\"" + a.baselines + "\": give all or none");
  // Said before the model runs, not after: the report is a folder.
  if (fs::exists(a.out) && !fs::is_directory(a.out)) throw InputError(a.out, "--out: is a file; give a folder for the report");

  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_torch_threads(threads);
  const ZsmstmRunner runner(a.model);
  const auto& info = runner.info();
  log_info("evaluate: model " + a.model + " (" + info.config.name + ", content hash " + info.content_hash + ")");

  Catalog catalog = Catalog::open_read_only(a.db);
  if (!a.corpus_root.empty()) catalog.set_corpus_root(a.corpus_root);
  const std::string root = catalog.corpus_root();
  StyleBank bank = StyleBank::open_read_only(a.bank);
  warn_if_style_bank_shard(bank, "evaluate");
  std::vector<std::string> failures;
  bool model_runs = true;
  std::unique_ptr<BankStyleResolver> resolver;
  try {
    bank.require_model(info.content_hash, style_modalities_to_string(info.style_modalities));
    resolver = std::make_unique<BankStyleResolver>(bank);
  } catch (const InputError& e) {
    model_runs = false;
    failures.push_back(std::string("the model cannot be evaluated with this bank: ") + e.what());
  }

  const EvaluationPairsCsv pairs = read_evaluation_pairs_csv(a.pairs);
  for (const auto& p : pairs.bad_rows) failures.push_back(p);

  EvaluationLoadOptions lo;
  lo.config = info.config;
  lo.max_target_segments = a.max_target_segments;
  lo.training_speakers = training_speakers(info);
  // The corpus' own manifest is looked for (a real corpus may have none: the bank's conditions then);
  // one named on the line must be there and read, or a typo would file pairs under the bank's.
  const std::string manifest =
      !a.speakers_manifest.empty() ? a.speakers_manifest : (fs::path(root) / "manifests" / "speakers.csv").string();
  if (!a.speakers_manifest.empty() && !fs::exists(a.speakers_manifest))
    throw InputError(a.speakers_manifest, "--speakers-manifest: no such file");
  if (fs::exists(manifest)) lo.conditions = read_speakers_manifest(manifest);
  for (const auto& s : bank.speakers())
    if (!lo.conditions.count(s.speaker)) lo.conditions[s.speaker] = s.condition;
  const std::string cf = !a.counterfactuals.empty() ? a.counterfactuals : (fs::path(root) / "counterfactuals.csv").string();
  // The default is looked for (a real corpus has none); a file named on the line must be there, or a
  // typo would drop the L1 and PCK study without a word.
  if (!a.counterfactuals.empty() && !fs::exists(a.counterfactuals))
    throw InputError(a.counterfactuals, "--counterfactuals: no such file");
  lo.ground_truth_files = read_ground_truth_index(cf, a.counterfactuals.empty() ? root : fs::path(cf).parent_path().string());
  if (!a.counterfactuals.empty() && lo.ground_truth_files.empty()) {  // asked for L1 and PCK, given none
    failures.push_back(a.counterfactuals + ": --counterfactuals lists no counterfactual: no L1 or PCK");
    log_warn("evaluate: " + failures.back());
  }
  log_info("evaluate: " + counted(pairs.rows.size(), "pair") + ", " + counted(lo.ground_truth_files.size(), "counterfactual") + " (" + cf + ")");

  // Pairs the model cannot transfer to (target not in the bank) are left out entirely, so every
  // system is measured on the same pairs.
  std::vector<EvaluationPairRow> rows;
  for (const auto& p : pairs.rows) {
    if (resolver) {
      try {
        resolver->resolve(p.target_speaker, 1.0);
      } catch (const Error& e) {
        failures.push_back("pair (" + p.source_interval + ", " + p.target_speaker + "): " + e.what());
        continue;
      }
    } else {
      failures.push_back("pair (" + p.source_interval + ", " + p.target_speaker + "): no model figures (the model does not match the bank " +
                         a.bank + "); baselines and ablations only");
    }
    rows.push_back(p);
  }
  EvaluationLoad load = load_evaluation(catalog, rows, lo);
  for (const auto& f : load.failures) failures.push_back(f);
  for (const auto& f : failures) log_warn("evaluate: " + f);

  std::vector<PoseSystem> systems;
  if (a.baselines == "all") systems = default_baselines();
  else systems.push_back(source_gestures_baseline());
  const auto& cases = load.inputs.cases;
  // The ground truth as a system of its own: its shares are what a model that reproduced it would
  // score, the corpus' own bound on the paper's share claims. Only when every pair has it, since
  // every system is measured on the same pairs.
  if (a.baselines == "all" && !cases.empty() &&
      std::all_of(cases.begin(), cases.end(), [](const EvaluationCase& c) { return c.ground_truth.has_value(); }))
    systems.push_back(counterfactual_reference());
  if (model_runs) {
    systems.push_back(model_pose_system("model", SystemRole::model, runner, load.source_features,
                                        [&](std::size_t i) { return resolver->resolve(cases[i].target_speaker, 1.0); },
                                        a.batch_windows));
    if (a.baselines == "all") {
      // The model with the source's own style: no transfer. The bank's style of the source speaker,
      // or (a speaker the bank lacks) the mean style of the source interval's own segments.
      std::map<std::string, std::vector<IntervalFeatures>> own;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (bank.speaker(cases[i].source_speaker)) continue;
        const IntervalFeatures& f = *load.source_features[i];
        const std::size_t S = static_cast<std::size_t>(info.config.segment_frames);
        for (std::size_t first = 0; first + S <= f.frames(); first += S) own[cases[i].source_interval].push_back(slice_frames(f, first, S));
      }
      auto own_styles = std::make_shared<std::map<std::string, std::vector<float>>>(speaker_styles(runner, own));
      systems.push_back(model_pose_system(
          "model_no_transfer", SystemRole::baseline, runner, load.source_features,
          [&, own_styles](std::size_t i) {
            if (bank.speaker(cases[i].source_speaker)) return resolver->resolve(cases[i].source_speaker, 1.0);
            const auto it = own_styles->find(cases[i].source_interval);
            if (it == own_styles->end()) throw Error("no style for source " + cases[i].source_interval + " (shorter than a segment)");
            return it->second;
          },
          a.batch_windows));
    }
  }
  // An ablation's style is the mean over evaluate's sample of the target's segments (it has no
  // bank). So the full model is measured that way too, as model_sampled_style, and the claims that
  // the full model beats each ablation compare those two: the same checkpoint given as an
  // ablation scores exactly like it (the bank's vectors average other segments, about 0.1 px of L1
  // apart on the default corpus).
  // A system of `r` whose target styles are the means over evaluate's sample of the targets' segments.
  const auto sampled_style_system = [&](const std::string& name, SystemRole role, const ZsmstmRunner& r) {
    auto styles = std::make_shared<std::map<std::string, std::vector<float>>>(speaker_styles(r, load.target_features));
    return model_pose_system(
        name, role, r, load.source_features, [&, styles](std::size_t i) { return styles->at(cases[i].target_speaker); }, a.batch_windows);
  };
  if (model_runs && !ablations.empty()) systems.push_back(sampled_style_system(kModelSampledStyle, SystemRole::reference, runner));
  std::vector<std::unique_ptr<ZsmstmRunner>> ablation_runners;
  for (const auto& [name, path] : ablations) {
    ablation_runners.push_back(std::make_unique<ZsmstmRunner>(path));
    const ZsmstmRunner& r = *ablation_runners.back();
    if (r.info().joints != info.joints)
      throw InputError(path, "the ablation " + name + " has another joint subset than the model");
    log_info("evaluate: ablation " + name + " (" + path + ", style from " + style_modalities_to_string(r.info().style_modalities) + ")");
    systems.push_back(sampled_style_system(name, SystemRole::ablation, r));
  }

  fs::create_directories(a.out);
  json report;
  if (!cases.empty()) {
    const std::vector<CasePoses> poses = run_pose_systems(load.inputs, systems);
    std::vector<EvaluatedSystem> evaluated;
    for (const auto& s : systems) evaluated.push_back({s.name, s.role});
    EvaluationOptions eo;
    eo.resamples = a.resamples;
    eo.seed = a.seed;
    report = evaluation_report(load.inputs, poses, evaluated, eo);
  } else {
    report["systems"] = json::array();
    report["metrics"] = json::array();
    report["pairs"] = json::array();
    report["conditions"] = json::object();
    report["targets"] = json::object();
    report["options"] = {{"bootstrap_resamples", a.resamples}, {"seed", a.seed}, {"level", 0.95}};
    failures.push_back("no pair could be evaluated");
  }
  // Nothing evaluated: an earlier report in --out (and its charts) is kept as it was, not replaced
  // by an empty one; a new folder gets the empty report, which lists the reasons.
  const bool keep_earlier = cases.empty() && fs::exists(fs::path(a.out) / "report.json");
  if (cases.empty())
    log_error("evaluate: no pair could be evaluated (the reasons above; " +
              (keep_earlier ? "the earlier report in " + a.out + " is left as it was)" : std::string("report.json lists them)")));
  json run;
  run["model"] = a.model;
  run["checkpoint"] = info.content_hash;
  run["style_modalities"] = style_modalities_to_string(info.style_modalities);
  run["bank"] = a.bank;
  run["catalog"] = a.db;
  run["pairs_file"] = a.pairs;
  run["counterfactuals"] = lo.ground_truth_files.empty() ? "" : cf;
  run["pairs_given"] = pairs.rows.size() + pairs.bad_rows.size();
  run["pairs_evaluated"] = cases.size();
  json abl = json::object();
  for (const auto& [name, path] : ablations) abl[name] = path;
  run["ablations"] = abl;
  report["run"] = run;
  report["claims"] = paper_claims_json(paper_claims(report));
  {  // Whether the bank's style space generalises (eval/style_space.h); parameters where the corpus has them.
    const StyleBankMatrix m = bank.matrix();
    std::vector<std::vector<float>> means;
    std::map<std::string, std::string> condition_of;
    for (const auto& name : m.speaker_names) {
      const auto s = bank.speaker(name);
      means.push_back(s ? s->mean : std::vector<float>{});
      condition_of[name] = lo.conditions.count(name) ? lo.conditions.at(name) : (s ? s->condition : "unknown");
    }
    const std::string params_path = (fs::path(root) / "style_params.csv").string();
    const StyleSpaceCheck ss = check_style_space(m.values, m.speaker_of_row, m.speaker_names, means, condition_of,
                                                 read_gesture_style_parameters(params_path));
    json nearest = json::object();
    for (const auto& [cond, n] : ss.segments)
      nearest[cond] = {{"own", ss.own.at(cond)}, {"segments", n}, {"share", n ? static_cast<double>(ss.own.at(cond)) / static_cast<double>(n) : 0.0}};
    report["style_space"] = {{"nearest_mean", nearest},
                             {"spearman", std::isnan(ss.spearman) ? json() : json(ss.spearman)},
                             {"speaker_pairs", ss.speaker_pairs},
                             {"style_parameters", fs::exists(params_path) ? params_path : ""}};
  }
  report["failures"] = failures;

  if (cases.empty() && !keep_earlier) remove_distance_charts(a.out);  // no chart of this report: none of an earlier one either
  const ChartOutcome charts = cases.empty() ? ChartOutcome{} : draw_distance_charts(report, a.out, a.gnuplot);
  report["charts"] = {{"files", charts.files}};
  if (!charts.problem.empty()) {
    report["charts"]["note"] = "Charts not drawn: " + charts.problem;
    log_error("evaluate: charts not drawn: " + charts.problem);
  }
  // Whole or not at all: a run killed here leaves the earlier report, not half of this one.
  if (!keep_earlier) {
    for (const auto& [name, text] : {std::pair{std::string("report.json"), json_text(report, 2) + "\n"},
                                     std::pair{std::string("report.md"), report_markdown(report)}}) {
      const fs::path final_path = fs::path(a.out) / name, tmp = final_path.string() + ".tmp";
      {
        std::ofstream f(tmp, std::ios::trunc);
        f << text;
        if (!f) throw InputError(tmp, "cannot be written");
      }
      fs::rename(tmp, final_path);
    }
  }

  const bool ok = failures.empty() && charts.problem.empty();
  log_info("evaluate: " + counted(cases.size(), "pair") + " evaluated, " + counted(failures.size(), "problem"));
  if (a.json_out) {
    json j{{"ok", ok},
           {"report", keep_earlier ? "" : (fs::path(a.out) / "report.json").string()},
           {"pairs_evaluated", cases.size()},
           {"failures", failures},
           {"charts", charts.files}};
    if (!charts.problem.empty()) j["charts_problem"] = charts.problem;
    std::cout << json_text(j) << "\n";
  } else {
    if (keep_earlier)
      std::cout << "no pair evaluated: the earlier report " << (fs::path(a.out) / "report.md").string() << " is not this run's\n";
    else
      std::cout << headline(report, a.out);
  }
  return ok ? kExitOk : kExitFailures;
}

}  // namespace

void add_evaluate_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<EvaluateArgs>();
  auto* cmd = app.add_subcommand(
      "evaluate",
      "The paper's objective evaluation: behaviour-dynamics distances of the model (and baselines, ablations) to each\n"
      "target speaker's style, as shares with bootstrap 95 % intervals per pair, target and condition (seen, unseen),\n"
      "L1 and PCK against the counterfactual ground truth where the corpus has it; writes report.json, report.md and\n"
      "charts like the paper's Figures 5 and 6 into --out. Exit 1 when a pair, the model or the charts failed.");
  cmd->add_option("--db", args->db, "Catalog written by `zsm-pipeline ingest`")->required();
  cmd->add_option("--bank", args->bank, "Style bank of --model (`zsm-pipeline style build`)")->required();
  cmd->add_option("--model", args->model, "Checkpoint written by `zsm-pipeline train`")->required();
  cmd->add_option("--pairs", args->pairs,
                  "CSV of pairs: source_interval,target_speaker[,condition], with a header naming them or without (the synthetic "
                  "corpus' manifests/eval_pairs.csv reads as it is)")
      ->required();
  cmd->add_option("--out", args->out, "Folder for report.json, report.md and the charts")->required();
  cmd->add_option("--baselines", args->baselines,
                  "all: the source's gestures, the target's mean pose, nearest-neighbour retrieval, the model without "
                  "transfer and, when every pair has it, the counterfactual ground truth itself; none: the source's gestures only")
      ->capture_default_str();
  cmd->add_option("--ablation", args->ablations, "NAME=MODEL: a model trained with fewer --style-modalities (repeatable)");
  cmd->add_option("--counterfactuals", args->counterfactuals,
                  "Ground truth index (default: counterfactuals.csv at the corpus root, when it exists)");
  cmd->add_option("--speakers-manifest", args->speakers_manifest,
                  "speaker,condition CSV for pairs without a condition (default: <corpus root>/manifests/speakers.csv, then the bank)");
  cmd->add_option("--corpus-root", args->corpus_root, "Where the catalog's corpus is now, when it has moved");
  cmd->add_option("--bootstrap", args->resamples, "Bootstrap resamples for the 95 % intervals")
      ->capture_default_str()
      ->check(at_least(100, "fewer resamples cannot place the ends of a 95 % interval"));
  cmd->add_option("--seed", args->seed, "Seed of the bootstrap resamples")->capture_default_str()->check(seed_number());
  cmd->add_option("--target-segments", args->max_target_segments, "At most this many segments per target speaker")
      ->capture_default_str()
      ->check(at_least_one());
  cmd->add_option("--batch-windows", args->batch_windows, "64-frame windows per model call")->capture_default_str()->check(at_least_one());
  cmd->add_option("--gnuplot", args->gnuplot, "The gnuplot program (name in PATH or a path)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "libtorch threads (default: all cores)")->check(thread_count());
  cmd->add_flag("--json", args->json_out, "Print one JSON object on stdout instead of the headline table");
  cmd->callback([args, &exit_status] { exit_status = run_evaluate(*args); });
}

}  // namespace zsm::cli
