// zsm-pipeline study: a perceptual-study kit (pipeline/study_kit.h), and `study score`, the
// figures of its answers (study/study_scoring.h).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "model/style_modalities.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "nodes/bank_style_resolver.h"
#include "pipeline/study_kit.h"
#include "storage/catalog.h"
#include "storage/style_bank.h"
#include "study/study_scoring.h"

namespace zsm::cli {
namespace {

struct StudyArgs {
  std::string db, bank, model, pairs, out, corpus_root, canvas = "640x480";
  std::uint64_t seed = 1;
  std::size_t per_session = 0, jobs = 0;
  int threads = 0;
  bool json = false, replace_key = false;
};

struct ScoreArgs {
  std::string key;
  std::vector<std::string> responses;
  double level = 0.95;
  bool json = false;
};

cv::Size parse_canvas(const std::string& text) {
  const auto x = text.find_first_of("xX");
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    w = std::stoi(text.substr(0, x));
    h = std::stoi(text.substr(x + 1));
  } catch (const std::exception&) {
    throw CLI::ValidationError("--canvas", "expected WIDTHxHEIGHT, e.g. 640x480");
  }
  if (w < 16 || h < 16 || w > 4096 || h > 4096 || w % 2 || h % 2) throw CLI::ValidationError("--canvas", "even sizes from 16 to 4096");
  return {w, h};
}

int run_study(const StudyArgs& a) {
  for (const auto& [name, value] : {std::pair{"--db", a.db}, {"--bank", a.bank}, {"--model", a.model}, {"--pairs", a.pairs}, {"--out", a.out}})
    if (value.empty()) throw CLI::RequiredError(name);
  StudyKitOptions o;
  o.out = a.out;
  o.seed = a.seed;
  o.per_session = a.per_session;
  o.canvas = parse_canvas(a.canvas);
  o.jobs = a.jobs;
  o.progress = stderr_is_terminal();
  o.replace_key = a.replace_key;

  std::vector<std::string> problems;
  auto pairs = read_study_pairs(a.pairs, problems);
  for (const auto& p : problems) log_warn("study: " + p);

  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_torch_threads(threads);
  const ZsmstmRunner runner(a.model);
  Catalog catalog = Catalog::open_read_only(a.db);
  if (!a.corpus_root.empty()) catalog.set_corpus_root(a.corpus_root);
  const StyleBank bank = StyleBank::open_read_only(a.bank);
  warn_if_style_bank_shard(bank, "study");
  bank.require_model(runner.info().content_hash, style_modalities_to_string(runner.info().style_modalities));
  // A pair without a condition takes its target's from the bank (seen: trained on), so that the
  // key and the scores can be split by condition.
  // One given that contradicts the bank (seen means trained on) is a problem, as in evaluate.
  for (auto& p : pairs)
    if (const auto s = bank.speaker(p.target_speaker); s && p.condition.empty()) p.condition = s->condition;
  std::erase_if(pairs, [&](const StudyPairRow& p) {
    const auto s = bank.speaker(p.target_speaker);
    if (!s || p.condition == s->condition) return false;  // the kit reports an unknown target
    problems.push_back(a.pairs + ": line " + std::to_string(p.line) + ": condition " + p.condition + ", but the bank's " + p.target_speaker +
                       " is " + s->condition + (s->condition == "seen" ? " (the model trained on it)" : " (the model never saw it)") +
                       ": left out");
    log_warn("study: " + problems.back());
    return true;
  });
  if (pairs.empty()) throw InputError(a.pairs, "no pair of the study is left" + (problems.empty() ? std::string() : ": " + problems.front()));
  const BankStyleResolver resolver(bank);
  const SynthesisStyleFn style = [&](const SynthesisJob& job) { return resolver.resolve(job.style_spec, job.style_scale); };

  StudyKitReport report = build_study_kit(runner, catalog, style, pairs, o);
  for (const auto& p : report.problems) log_warn("study: " + p);  // the pairs file's were logged as read
  report.problems.insert(report.problems.begin(), problems.begin(), problems.end());
  for (const auto& n : report.notes) log_warn("study: " + n);
  log_info("study: " + counted(report.design.pairs.size(), "stimulus", "stimuli") + " in " + counted(report.design.sessions, "session") +
           ", " + counted(report.videos, "video") + "; open " + report.page_path + " (give participants " + a.out +
           "/kit; keep " + report.key_path + ")");
  if (a.json) {
    std::cout << json_text(study_kit_report_json(report)) << std::endl;
  } else {
    std::cout << report.page_path << "\n" << report.key_path << "\n";
  }
  return report.problems.empty() ? kExitOk : kExitFailures;
}

int run_score(const ScoreArgs& a) {
  const auto key = read_study_key(a.key);
  std::vector<StudyResponse> responses;
  std::vector<std::string> problems;
  for (const auto& path : a.responses) {
    try {  // a file that cannot be read, or lacks a column, is that file's problem: the others are scored
      auto rows = read_study_responses(path, problems);
      responses.insert(responses.end(), rows.begin(), rows.end());
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
  }
  StudyScores scores = score_study(key, responses, a.level);
  scores.problems.insert(scores.problems.begin(), problems.begin(), problems.end());
  for (const auto& p : scores.problems) log_warn("study score: " + p);
  if (a.json) {
    nlohmann::json j = study_scores_json(scores);
    j["ok"] = scores.included > 0 && scores.problems.empty();  // as the exit status
    std::cout << json_text(j) << std::endl;
  } else {
    std::cout << study_scores_text(scores);
  }
  if (scores.included == 0) {
    log_error("study score: no participant left to score (" + std::to_string(scores.participants) + " read)");
    return kExitFailures;
  }
  // Rows left out (an answer outside 1-5, an unknown stimulus, a repeated answer): scored without them, not a full success.
  return scores.problems.empty() ? kExitOk : kExitFailures;
}

}  // namespace

void add_study_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<StudyArgs>();
  auto score = std::make_shared<ScoreArgs>();
  auto* cmd = app.add_subcommand(
      "study",
      "Make a perceptual-study kit (the paper's section 3.4): per (source interval, target speaker) pair the Reference (the target's\n"
      "own gestures), the model's transfer and the source's own gestures as Animation A / B (seeded, balanced), stick-figure mp4s\n"
      "with speech, a side-by-side of the three, key.csv (which side is the model) and kit/index.html, the study itself (offline).\n"
      "  study --db CATALOG --bank BANK --model MODEL --pairs PAIRS.csv --out DIR [--seed N] [--per-session N]\n"
      "  study score --key DIR/key.csv --responses R.csv... [--json]");
  cmd->require_subcommand(0, 1);
  cmd->add_option("--db", args->db, "Catalog written by `zsm-pipeline ingest`");
  cmd->add_option("--bank", args->bank, "Style bank of the target speakers (`style build` with the same --model)");
  cmd->add_option("--model", args->model, "Checkpoint written by `zsm-pipeline train`");
  cmd->add_option("--pairs", args->pairs,
                  "CSV: a header naming source (or source_interval), target_speaker (or style), optionally reference and "
                  "condition; or no header and rows source_interval,target_speaker[,condition]; a corpus' "
                  "manifests/eval_pairs.csv reads as is");
  cmd->add_option("--out", args->out, "Kit folder: kit/ (index.html, videos/) for participants, key.csv and poses/ for you");
  cmd->add_option("--seed", args->seed, "Seed of the A/B sides, the order and the attention checks")->capture_default_str()->check(seed_number());
  cmd->add_option("--per-session", args->per_session, "Stimuli per session (0: one session of all)")->capture_default_str();
  cmd->add_option("--canvas", args->canvas, "Size of each animation (WIDTHxHEIGHT, even)")->capture_default_str();
  cmd->add_option("--corpus-root", args->corpus_root, "Where the catalog's corpus is now, when it was moved");
  cmd->add_option("--threads", args->threads, "libtorch threads (default: all cores)")->check(thread_count());
  cmd->add_option("-j,--jobs", args->jobs, "Frames drawn in parallel per render; 0 = all cores")->capture_default_str()->check(thread_count(true));
  cmd->add_flag("--replace-key", args->replace_key,
                "Replace a key.csv of another design already in --out (answers collected with it no longer score); without it "
                "such a kit is refused");
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");

  auto* sc = cmd->add_subcommand("score",
                                 "Score a study's answers: per factor the mean (higher = the Reference closer to the model), confidence "
                                 "intervals, paired t-tests between factors, over all stimuli and per condition of the key (seen / "
                                 "unseen); participants failing attention checks excluded and counted");
  sc->add_option("--key", score->key, "key.csv written by `zsm-pipeline study`")->required();
  sc->add_option("--responses", score->responses, "Answers exported by the study page (one or more CSV files)")->required()->expected(1, -1);
  sc->add_option("--level", score->level, "Confidence level of the intervals")->check(CLI::Range(0.5, 0.999))->capture_default_str();
  sc->add_flag("--json", score->json, "Print one JSON object on stdout");
  sc->callback([cmd, score, &exit_status] {
    // Options after `score` that score lacks fall through to `study` (for -q anywhere): a kit's
    // option there is a mistake, not something to ignore.
    for (const CLI::Option* opt : cmd->get_options())
      if (opt->count() > 0 && opt->get_name() != "--help")
        throw CLI::ValidationError(opt->get_name(), "is an option of `study` (making a kit), not of `study score`");
    exit_status = run_score(*score);
  });
  cmd->callback([cmd, sc, args, &exit_status] {
    if (sc->parsed()) return;
    exit_status = run_study(*args);
  });
}

}  // namespace zsm::cli
