// zsm-pipeline synthesize: a catalogued interval's content (speech and text, never its pose)
// gestured in another style, for the whole interval (model/interval_synthesis.h), written as a
// PATS interval file (nodes/synthesized_interval.h). One pair (--source) or many (--pairs CSV), both
// through the same flow graph (pipeline/synthesis_graph.h).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <optional>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "cli/shard_option.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/output_over_input.h"
#include "core/text_case.h"
#include "model/style_modalities.h"
#include "model/style_spec.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "nodes/bank_style_resolver.h"
#include "nodes/synthesized_interval.h"
#include "pipeline/speaker_folder_styles.h"
#include "pipeline/synthesis_graph.h"
#include "storage/catalog.h"
#include "storage/header_csv.h"
#include "storage/intervals_csv.h"
#include "storage/style_bank.h"
#include "storage/synthesis_pairs_csv.h"

namespace zsm::cli {

namespace {

namespace fs = std::filesystem;

struct SynthesizeArgs {
  std::string db, model, source, style, bank, style_from, style_speaker, pairs, out, corpus_root;
  std::string shard;  // --shard I/N|slurm, --pairs only
  double style_scale = 1.0;
  int threads = 0;
  std::size_t jobs = 1, batch_pairs = 8, max_windows = 32;
  bool json = false;
};

void print_outcome(const SynthesisOutcome& o) {
  if (o.ok) {
    log_info("synthesize: wrote " + o.job.out_path + " (" + std::to_string(o.frames) + " frames, source " + o.job.source_id +
             ", style " + o.job.style_spec + ", scale " + format_style_scale(o.job.style_scale) + ")");
    if (!o.note.empty()) log_warn("synthesize: " + o.job.source_id + ": " + o.note);
  }
}

int run_synthesize(const SynthesizeArgs& a) {
  const bool pairs_mode = !a.pairs.empty();
  if (!a.shard.empty() && !pairs_mode) throw CLI::ValidationError("--shard", "--shard divides the pairs of --pairs PAIRS.csv");
  const auto shard = resolve_shard_option(a.shard, "synthesize");
  if (!shard) return kExitUsage;
  if (pairs_mode == !a.source.empty()) throw CLI::ValidationError("--source/--pairs", "give exactly one of --source ID or --pairs PAIRS.csv");
  if (pairs_mode && !a.style_from.empty()) throw CLI::ValidationError("--style-from", "--pairs takes its styles from the bank (--bank); --style-from is for one --source");
  if (pairs_mode && !a.style.empty()) throw CLI::ValidationError("--style", "with --pairs the style is the CSV's style column");
  if (!pairs_mode && a.style.empty() == a.style_from.empty())
    throw CLI::ValidationError("--style/--style-from", "give exactly one of --style SPEC (with --bank) or --style-from DIR");
  if ((pairs_mode || !a.style.empty()) && a.bank.empty()) throw CLI::ValidationError("--bank", "--style and --pairs need --bank BANK");
  if (!a.style_from.empty() && a.style_scale != 1.0 && a.bank.empty())
    throw CLI::ValidationError("--style-scale", "scaling moves away from a bank's mean style: give --bank with --style-from");
  if (!a.style.empty()) {
    try {
      parse_style_spec(a.style);
    } catch (const Error& e) {
      throw CLI::ValidationError("--style", e.what());
    }
  }

  refuse_output_over_inputs(a.out, {{"catalog", a.db}, {"style bank", a.bank}, {"checkpoint", a.model}, {"pairs file", a.pairs}});
  {  // before the model is loaded and anything is computed
    std::error_code ec;
    if (pairs_mode && fs::exists(a.out, ec) && !fs::is_directory(a.out, ec))
      throw CLI::ValidationError("--out", a.out + " is a file: with --pairs, --out is a folder (one .h5 per pair)");
    if (!pairs_mode && fs::is_directory(a.out, ec))
      throw CLI::ValidationError("--out", a.out + " is a folder: with --source, --out is the .h5 file to write");
    if (const std::string ext = to_lower_ascii(fs::path(a.out).extension().string()); !pairs_mode && ext != ".h5" && ext != ".hdf5")
      throw CLI::ValidationError("--out", a.out + ": synthesize writes a PATS interval file (HDF5): name it .h5 (`render` draws it as an mp4)");
  }

  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_torch_threads(threads);
  const ZsmstmRunner runner(a.model);
  const auto& info = runner.info();
  log_info("synthesize: model " + a.model + " (" + info.config.name + ", content hash " + info.content_hash + "), " +
           std::to_string(threads) + " threads, windows: " + synthesis_windowing_text(runner));

  Catalog catalog = Catalog::open_read_only(a.db);
  if (!a.corpus_root.empty()) catalog.set_corpus_root(a.corpus_root);
  std::map<std::string, CatalogInterval> intervals;
  for (auto& iv : catalog.intervals()) intervals.emplace(iv.interval_id, std::move(iv));

  std::optional<StyleBank> bank;
  std::unique_ptr<BankStyleResolver> resolver;
  if (!a.bank.empty()) {
    bank.emplace(StyleBank::open_read_only(a.bank));
    warn_if_style_bank_shard(*bank, "synthesize");
    resolver = std::make_unique<BankStyleResolver>(*bank);  // InputError when empty
    bank->require_model(info.content_hash, style_modalities_to_string(info.style_modalities));
  }
  std::vector<std::string> problems;        // rows of --pairs that could not be used: failed pairs
  std::vector<std::string> style_problems;  // files of --style-from that could not be used: not outputs, still not a full success
  std::vector<float> folder_style;
  std::string folder_spec;
  if (!a.style_from.empty()) {
    // The same vectors `style add` would enrol for this folder; the style is their mean, as a bank
    // speaker's is.
    const auto styles = speaker_folder_styles(runner, a.style_from, a.style_speaker, kDefaultSegmentHop);
    const auto& seg = styles.folder;
    for (const auto& p : seg.problems) {  // the style is the rest's mean, as `style add` enrols it; not a full success
      log_warn("synthesize: --style-from: " + p);
      style_problems.push_back("--style-from: " + p);
    }
    std::vector<const std::vector<float>*> vectors;
    for (const auto& v : styles.vectors) vectors.push_back(&v);
    double spread = 0;
    mean_and_spread(vectors, runner.style_dim(), folder_style, spread);
    if (a.style_scale != 1.0) folder_style = scale_style(folder_style, bank->mean_style(), a.style_scale);
    folder_spec = "folder " + a.style_from + " speaker " + seg.speaker;
    log_info("synthesize: style of " + seg.speaker + " from " + counted(seg.segments.size(), "segment") + " of " + a.style_from +
             " (zero-shot: nothing trained)" +
             (seg.segments_without_text > 0
                  ? "; " + counted(seg.segments_without_text, "segment") + " left out where text/bert ends before them"
                  : std::string()));
  }
  const SynthesisStyleFn style_fn = [&](const SynthesisJob& job) -> std::vector<float> {
    if (!folder_style.empty()) return folder_style;
    return resolver->resolve(job.style_spec, job.style_scale);
  };

  // The jobs; pairs whose source is unknown or whose output repeats another's are failures already.
  std::vector<SynthesisJob> jobs;
  std::vector<SynthesisOutcome> early;
  std::vector<SynthesisPairRow> rows;
  if (pairs_mode) {
    rows = read_synthesis_pairs_csv(a.pairs, a.style_scale, problems);
    if (!shard->whole()) {
      // A pair belongs to the shard of its output file's name; the CSV's bad lines to shard 0.
      const std::size_t listed = rows.size();
      std::erase_if(rows, [&](const SynthesisPairRow& r) { return !shard->owns(synthesis_pair_file_name(r.source, r.style, r.scale)); });
      if (shard->index != 0) problems.clear();
      log_info("synthesize: shard " + shard->label() + ": " + std::to_string(rows.size()) + " of the " +
               counted(listed, "pair") + " of " + a.pairs);
    }
    for (const auto& p : problems) log_warn("synthesize: " + p);
  } else {
    rows.push_back({0, a.source, a.style_from.empty() ? a.style : folder_spec, a.style_scale});
  }
  std::map<std::string, std::size_t> outputs;  // output file -> the row that writes it
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SynthesisJob job;
    job.index = i;
    job.source_id = rows[i].source;
    job.style_spec = rows[i].style;
    job.style_scale = rows[i].scale;
    job.out_path = pairs_mode ? (fs::path(a.out) / synthesis_pair_file_name(job.source_id, job.style_spec, job.style_scale)).string() : a.out;
    const auto it = intervals.find(job.source_id);
    std::string problem;
    if (it == intervals.end())
      problem = a.db + ": no interval \"" + job.source_id + "\" in the catalog (list them with `zsm-pipeline catalog intervals`)";
    else if (const auto [at, fresh] = outputs.emplace(job.out_path, i); !fresh) {
      const SynthesisPairRow& earlier = rows[at->second];
      problem = a.pairs + ": line " + std::to_string(rows[i].line) +
                (earlier.source == rows[i].source && earlier.style == rows[i].style && earlier.scale == rows[i].scale
                     ? " repeats an earlier pair (same output " + job.out_path + ")"
                     : " (style " + rows[i].style + ") would write the file of line " + std::to_string(earlier.line) + " (style " +
                           earlier.style + "): " + job.out_path + "; the two styles differ only in characters a file name cannot keep");
    }
    if (!problem.empty()) {
      SynthesisOutcome o;
      o.job = job;
      o.failed = SynthesisStage::kSource;
      o.reason = problem;
      if (pairs_mode) log_warn("synthesize: " + problem);  // one pair: said once, as the error below
      early.push_back(std::move(o));
      continue;
    }
    job.source_speaker = it->second.speaker;
    job.source_path = catalog.resolve_path(it->second.path);
    job.source_frames = it->second.frames;
    if (same_file(job.out_path, job.source_path)) {
      SynthesisOutcome o;
      o.job = job;
      o.failed = SynthesisStage::kSource;
      o.reason = job.out_path + ": is the source interval's own file; choose another --out";
      if (pairs_mode) log_warn("synthesize: " + o.reason);
      early.push_back(std::move(o));
      continue;
    }
    jobs.push_back(std::move(job));
  }

  SynthesisGraphOptions options;
  options.jobs = a.jobs;
  options.batch_pairs = a.batch_pairs;
  options.max_windows = a.max_windows;
  options.warn_failures = pairs_mode;
  SynthesisReport report = run_synthesis_graph(runner, std::move(jobs), style_fn, options);
  for (const auto& o : report.outcomes) print_outcome(o);
  for (auto& o : early) {
    ++report.failed;
    report.outcomes.push_back(std::move(o));
  }
  std::sort(report.outcomes.begin(), report.outcomes.end(),
            [](const SynthesisOutcome& x, const SynthesisOutcome& y) { return x.job.index < y.job.index; });
  log_info("synthesize: " + std::to_string(report.ok) + " written, " + std::to_string(report.failed + problems.size()) + " failed" +
           (style_problems.empty() ? std::string()
                                   : "; the style is the mean of the rest of --style-from, " + std::to_string(style_problems.size()) +
                                         " of its files could not be used"));
  if (!pairs_mode && report.failed > 0) log_error("synthesize: " + report.outcomes.front().reason);

  if (a.json) {
    nlohmann::json j = synthesis_report_json(report);
    j["model"] = a.model;
    j["checkpoint"] = info.content_hash;
    j["windowing"] = synthesis_windowing_text(runner);
    std::vector<std::string> all = problems;
    all.insert(all.end(), style_problems.begin(), style_problems.end());
    j["problems"] = all;
    j["failed"] = report.failed + problems.size();  // bad rows fail too, as the log line counts them
    j["ok"] = report.failed == 0 && all.empty();  // the exit status' full success
    std::cout << json_text(j) << "\n";
  } else {
    for (const auto& o : report.outcomes)
      if (o.ok) std::cout << o.job.out_path << "\n";
  }
  return report.failed == 0 && problems.empty() && style_problems.empty() ? kExitOk : kExitFailures;
}

}  // namespace

void add_synthesize_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<SynthesizeArgs>();
  auto* cmd = app.add_subcommand(
      "synthesize",
      "Gesture a catalogued interval's speech and text (never its pose) in another speaker's style, zero-shot, for the\n"
      "whole interval, and write it as a PATS interval file (pose/data in the source's pixel frame, pose/normalize,\n"
      "the source's audio and text keys, attributes naming source, style, scale and checkpoint).\n"
      "  one pair:   --source ID (--style SPEC --bank BANK | --style-from DIR [--style-speaker NAME]) --out OUT.h5\n"
      "  many pairs: --pairs PAIRS.csv (columns source,style[,style_scale]) --bank BANK --out DIR\n"
      "SPEC: a speaker of the bank (oliver), a bank vector (#42) or a mix (oliver*0.7+seth*0.3; weights are normalised).");
  cmd->add_option("--db", args->db, "Catalog written by `zsm-pipeline ingest` (where the source interval is found)")->required();
  cmd->add_option("--model", args->model, "Checkpoint written by `zsm-pipeline train`")->required();
  cmd->add_option("--source", args->source, "Interval id of the source (its speech and text are gestured)");
  cmd->add_option("--pairs", args->pairs, "CSV of pairs: a header naming source,style[,style_scale] (or evaluate's column names), or no header and rows source_interval,target_speaker[,condition]; --out is then a folder");
  cmd->add_option("--style", args->style, "Style spec: SPEAKER, #VECTOR_ID or A*0.7+B*0.3 (weights normalised to sum 1)");
  cmd->add_option("--bank", args->bank, "Style bank written by `zsm-pipeline style build` with the same --model");
  cmd->add_option("--style-from", args->style_from,
                  "Zero-shot style from a folder (PATS layout or raw speaker videos) instead of the bank");
  cmd->add_option("--style-speaker", args->style_speaker, "Speaker of --style-from (needed when the folder holds several)");
  cmd->add_option("--style-scale", args->style_scale,
                  "Move the style from the bank's mean style: mean + S * (style - mean); 1 keeps it, 0 is the average style, >1 exaggerates")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            return parse_finite_double(s) ? std::string() : "needs a finite number, got \"" + s + "\"";
          },
          "finite", "finite"));
  cmd->add_option("--out", args->out, "Output file (--source) or folder (--pairs: <source>__<style>[__x<scale>].h5)")->required();
  cmd->add_option("--corpus-root", args->corpus_root,
                  "Where the catalog's corpus is now, when it was moved without its catalog (default: the root ingest recorded)");
  cmd->add_option("--threads", args->threads, "libtorch threads (default: all cores)")->check(thread_count());
  add_shard_option(*cmd, args->shard);
  cmd->add_option("--jobs", args->jobs, "Pairs read concurrently")->capture_default_str()->check(thread_count());
  cmd->add_option("--batch-pairs", args->batch_pairs, "Pairs per inference batch")->capture_default_str()->check(at_least_one());
  cmd->add_option("--batch-windows", args->max_windows, "64-frame windows per model call")->capture_default_str()->check(at_least_one());
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
  cmd->callback([args, &exit_status] { exit_status = run_synthesize(*args); });
}

}  // namespace zsm::cli
