// zsm-pipeline ingest ROOT --db PATH [--jobs N] [--hop FRAMES] [--batch-size N] [--file-timeout S]
//                      [--in-process] [--shard I/N|slurm] [--json]
// Catalogs a PATS-layout folder (pipeline/ingest_graph.h). One summary line on stderr, the first
// failures with file and reason; --json prints the report as one JSON object on stdout.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "cli/shard_option.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "pipeline/ingest_graph.h"
#include "pipeline/raw_ingest_graph.h"
#include "storage/pats_corpus_listing.h"

namespace zsm::cli {
namespace {

struct IngestArgs {
  IngestOptions options;
  bool json = false;
  std::string pats_out;          // raw speaker folder only: where its PATS folder is written
  double max_gap_seconds = 0.5;  // raw speaker folder only: detection gaps filled up to this
  double max_unreadable_share = 0.1;  // raw speaker folder only: unreadable OpenPose frames tolerated
  std::size_t show_failures = 20;
  bool in_process = false;
  std::string shard;  // --shard: empty = the whole corpus
};

nlohmann::json report_json(const IngestReport& r) {
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : r.failures)
    failures.push_back({{"interval_id", f.interval_id}, {"path", f.path}, {"stage", f.stage}, {"reason", f.reason}});
  nlohmann::json notes = nlohmann::json::array();
  for (const auto& n : r.notes) notes.push_back({{"interval_id", n.interval_id}, {"path", n.path}, {"note", n.note}});
  return {{"intervals_ok", r.intervals_ok},
          {"intervals_failed", r.intervals_failed},
          {"intervals_skipped", r.intervals_skipped},
          {"intervals_unchanged", r.intervals_unchanged},
          {"transform_rows_without_file", r.transform_rows_without_file},
          {"segments", r.segments},
          {"speakers", r.speakers},
          {"shard", r.shard},
          {"jobs", r.jobs},
          {"read_in", r.read_in_workers ? "worker processes" : "this process"},
          {"seconds", r.seconds},
          {"failures", failures},
          {"notes", notes}};
}

void run(const IngestArgs& args, int& exit_status) {
  const auto& root = args.options.root;
  // A run refused before it ingests anything: said on stderr, and with --json as the one JSON
  // object stdout gets, as every other failure of the CLI is.
  const auto refuse = [&](const std::string& message, int status) {
    log_error(message);
    if (args.json) std::cout << json_text(nlohmann::json{{"ok", false}, {"error", message}}) << std::endl;
    exit_status = status;
  };
  IngestOptions options = args.options;
  if (args.in_process) options.read_in = IngestOptions::ReadIn::kThreads;
  const bool pats_folder = std::filesystem::exists(std::filesystem::path(root) / kIntervalsCsvName);
  const auto shard = resolve_shard_option(args.shard, "ingest");
  if (!shard) {
    exit_status = kExitUsage;
    return;
  }
  options.shard = *shard;
  if (!shard->whole() && !pats_folder)
    return refuse("ingest: --shard needs a PATS folder (" + root + " has no " + kIntervalsCsvName +
                      "); a raw speaker folder is converted whole: run ingest once without --shard",
                  kExitUsage);
  if (pats_folder) {
    try {  // before anything is written
      check_catalog_for_ingest(options.db_path, root);
    } catch (const InputError& e) {
      return refuse("ingest: --db " + std::string(e.what()), kExitUsage);
    }
  }
  std::optional<RawIngestReport> raw;
  if (!pats_folder) {
    // A raw speaker folder (<root>/<speaker>/<video> + OpenPose JSON): write its PATS folder first.
    RawIngestOptions raw_options;
    raw_options.raw_root = root;
    raw_options.pats_out = args.pats_out;
    raw_options.jobs = options.jobs;
    raw_options.max_gap_seconds = args.max_gap_seconds;
    raw_options.max_unreadable_share = args.max_unreadable_share;
    raw_options.progress = options.progress;
    // Once ROOT is known to be a raw folder, before anything is converted.
    raw_options.before_writing = [&](const std::string& pats_out) { check_catalog_for_ingest(options.db_path, pats_out); };
    try {
      raw = run_raw_ingest(raw_options);
    } catch (const PatsOutRefused& e) {  // a folder raw ingest may not write: the flag's fault when given
      return refuse("ingest: " + std::string(args.pats_out.empty() ? "" : "--pats-out ") + e.what(),
                    args.pats_out.empty() ? kExitFailures : kExitUsage);
    } catch (const InputError& e) {
      if (e.path() == options.db_path) return refuse("ingest: --db " + std::string(e.what()), kExitUsage);
      if (e.path() != root)  // a raw folder whose manifest (splits.csv) or output is at fault
        return refuse("ingest: " + std::string(e.what()), kExitFailures);
      return refuse("ingest: ROOT has no " + std::string(kIntervalsCsvName) + ": not a PATS folder, nor a raw speaker folder: " + e.what(),
                    kExitUsage);
    }
    options.root = raw->pats_out;
    for (const auto& v : raw->videos)
      if (!v.ok()) options.upstream_failures.push_back({v.interval_id, v.speaker, v.video_path, v.reason(), "raw_video"});
  }
  const IngestReport report = run_pats_ingest(options);
  char timing[64];
  std::snprintf(timing, sizeof timing, "%.1f s", report.seconds);
  std::string summary = "ingest" + (options.shard.whole() ? std::string() : " of shard " + report.shard) + ": " +
                        counted(report.intervals_ok, "interval") + " ok (" +
                        std::to_string(report.intervals_unchanged) + " unchanged), " +
                        std::to_string(report.intervals_failed) + " failed, " + std::to_string(report.intervals_skipped) +
                        " skipped; " + counted(report.segments, "segment") + ", " +
                        counted(report.speakers, "speaker") + " in " + args.options.db_path + " (" + timing + ")";
  if (!report.notes.empty())
    summary += "; " + counted(report.notes.size(), "note") +
               " (optional keys absent, lengths that differ from the pose, frames without a pose: catalogued, "
               "segments cut where the modalities and a pose cover them; --json lists them)";
  log_info(summary);
  // Warnings, so -q shows them too: an exit status of 1 always comes with its reasons.
  const std::size_t shown = std::min(args.show_failures, report.failures.size());
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& f = report.failures[i];
    log_warn("failed: " + (f.stage.empty() ? "" : f.stage + ": ") + f.path +
             (f.interval_id.empty() ? "" : " (interval " + f.interval_id + ")") + ": " + f.reason);
  }
  if (shown > 0 && shown < report.failures.size())
    log_warn("... and " + std::to_string(report.failures.size() - shown) +
             " more failures (all are in the JSON report and in `zsm-pipeline catalog stats`)");
  if (args.json) {
    nlohmann::json j = report_json(report);
    if (raw) j["raw_ingest"] = raw_ingest_report_json(*raw);
    j["ok"] = report.intervals_failed == 0;  // as the exit status
    std::cout << json_text(j) << std::endl;
  }
  exit_status = report.intervals_failed ? kExitFailures : kExitOk;
}

}  // namespace

void add_ingest_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<IngestArgs>();
  auto* cmd = app.add_subcommand(
      "ingest",
      "Catalog a PATS-layout folder: validate every processed/<speaker>/<id>.h5 against "
      "cmu_intervals_df.csv, cut 64-frame segments, write speakers, intervals, segments and failures "
      "to an SQLite catalog. A raw speaker folder (videos + OpenPose JSON, see --pats-out) is first "
      "converted to a PATS folder. Reruns skip unchanged files. Files are read in zsm-ingest-worker processes "
      "(one per job; $ZSM_INGEST_WORKER overrides where it is looked for). Exit 0: all ok, 1: some intervals "
      "failed, 2: usage.");
  cmd->add_option("root", args->options.root,
                  "PATS folder (holds cmu_intervals_df.csv and processed/) or raw speaker folder (<speaker>/<video>)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--db", args->options.db_path, "Catalog database to create or update (SQLite)")->required();
  cmd->add_option("--jobs,-j", args->options.jobs,
                  "Intervals read and validated in parallel, each job a zsm-ingest-worker process (0 = all cores)")
      ->default_val(0)
      ->check(thread_count(true));
  cmd->add_option("--file-timeout", args->options.worker_timeout_seconds,
                  "Seconds a worker may take over one file; past it the worker is stopped and the file recorded "
                  "as failed (a hung read on a damaged file or a stalled network share)")
      ->default_val(600)
      ->check(at_least_one());
  cmd->add_flag("--in-process", args->in_process,
                "Read the files in threads of this process instead of worker processes (for a debugger; HDF5's "
                "one global lock then keeps --jobs from speeding it up, and a crash on a file ends the run)");
  cmd->add_option("--hop", args->options.hop, "Frames between the starts of consecutive 64-frame segments")
      ->default_val(kDefaultSegmentHop)
      ->check(at_least_one());
  cmd->add_option("--batch-size", args->options.batch_size, "Intervals per database transaction")
      ->default_val(64)
      ->check(at_least_one());
  cmd->add_option("--show-failures", args->show_failures, "Failures listed on stderr (all are in --json)")
      ->default_val(20);
  cmd->add_flag("--json", args->json, "Print the report as one JSON object on stdout");
  add_shard_option(*cmd, args->shard);
  cmd->add_option("--pats-out", args->pats_out,
                  "ROOT without cmu_intervals_df.csv is a raw speaker folder (<ROOT>/<speaker>/<video> with its "
                  "OpenPose JSON folder <video stem>_openpose/ beside it): the PATS folder written from it and "
                  "then catalogued (default: <ROOT>/../<ROOT name>_pats)");
  cmd->add_option("--max-gap", args->max_gap_seconds,
                  "Raw speaker folder: fill detection gaps up to this many seconds by interpolation (confidence 0)")
      ->default_val(0.5)
      ->check(CLI::Range(0.0, 3600.0).description("seconds, 0 to 3600"));
  cmd->add_option("--max-unreadable-frames", args->max_unreadable_share,
                  "Raw speaker folder: share of a video's *_keypoints.json files that may be unreadable (truncated, "
                  "garbage, wrong keypoint lists); each is read as a frame with no detection, filled like a gap, and "
                  "named in the report; more fails the video")
      ->default_val(0.1)
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([args, &exit_status] { run(*args, exit_status); });
}

}  // namespace zsm::cli
