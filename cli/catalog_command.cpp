// zsm-pipeline catalog stats --db PATH [--json]
// Per speaker and split: intervals, segments and seconds (pose frames / 15); and the failures of
// the last ingest.
// zsm-pipeline catalog intervals --db PATH [--speaker S...] [--split X...] [--json]
// One line per catalogued interval: the ids synthesize, evaluate and study take.
// zsm-pipeline catalog merge --out PATH SHARD.db... [--json]
// The shards of `ingest --shard I/N` as one catalog (storage/catalog_merge.h).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "cli/commands.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/pats_interval.h"
#include "core/text_case.h"
#include "core/text_columns.h"
#include "storage/catalog.h"
#include "storage/catalog_merge.h"

namespace zsm::cli {
namespace {

struct StatsArgs {
  std::string db_path;
  bool json = false;
};

struct Counts {
  std::size_t intervals = 0, segments = 0, segments_with_text = 0;
  std::size_t intervals_with_notes = 0;  // absent optional keys or lengths that differ from the pose
  std::size_t intervals_partly_covered = 0;  // a required key or text/bert covers fewer frames than the pose
  double seconds = 0;
};

void run_stats(const StatsArgs& args, int& exit_status) {
  const Catalog catalog = Catalog::open_read_only(args.db_path);
  std::map<std::pair<std::string, std::string>, Counts> by_group;
  Counts total;
  for (const auto& iv : catalog.intervals()) {
    const bool partly = iv.covered_frames < iv.frames || (iv.has_bert && iv.text_frames < iv.frames);
    for (Counts* c : {&by_group[{iv.speaker, iv.split}], &total}) {
      ++c->intervals;
      c->seconds += static_cast<double>(iv.frames) / kPatsFps;
      c->intervals_with_notes += !iv.notes.empty();
      c->intervals_partly_covered += partly;
    }
  }
  for (const auto& seg : catalog.segments()) {
    for (Counts* c : {&by_group[{seg.speaker, seg.split}], &total}) {
      ++c->segments;
      c->segments_with_text += seg.text_covered;
    }
  }
  const auto failures = catalog.failures();
  if (args.json) {
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& [key, c] : by_group)
      groups.push_back({{"speaker", key.first}, {"split", key.second}, {"intervals", c.intervals},
                        {"segments", c.segments}, {"segments_with_text", c.segments_with_text},
                        {"intervals_with_notes", c.intervals_with_notes},
                        {"intervals_partly_covered", c.intervals_partly_covered}, {"seconds", c.seconds}});
    nlohmann::json f = nlohmann::json::array();
    for (const auto& x : failures)
      f.push_back({{"interval_id", x.interval_id}, {"speaker", x.speaker}, {"path", x.path}, {"reason", x.reason}});
    nlohmann::json out = {{"ok", true},
                          {"db", args.db_path},
                          {"corpus_root", catalog.meta("corpus_root").value_or("")},
                          {"hop", catalog.meta("hop").value_or("")},
                          {"shard", catalog.meta("shard").value_or("")},
                          {"ingest_state", catalog.meta("ingest_state").value_or("")},
                          {"speakers", catalog.speakers().size()},
                          {"intervals", total.intervals},
                          {"segments", total.segments},
                          {"segments_with_text", total.segments_with_text},
                          {"intervals_with_notes", total.intervals_with_notes},
                          {"intervals_partly_covered", total.intervals_partly_covered},
                          {"seconds", total.seconds},
                          {"groups", groups},
                          {"failures", f}};
    std::cout << json_text(out) << std::endl;
  } else {
    std::printf("%-24s %-6s %10s %10s %10s %10s %10s\n", "speaker", "split", "intervals", "segments", "with text", "notes",
                "seconds");
    const auto row = [](const std::string& speaker, const std::string& split, const Counts& c) {
      std::printf("%s %-6s %10zu %10zu %10zu %10zu %10.1f\n", padded_column(speaker, 24).c_str(), split.c_str(), c.intervals, c.segments,
                  c.segments_with_text, c.intervals_with_notes, c.seconds);
    };
    for (const auto& [key, c] : by_group) row(key.first, key.second, c);
    row("total", "", total);
    if (total.intervals_partly_covered)
      std::printf("%zu intervals whose text or audio covers fewer frames than the pose (segments cut where they do)\n",
                  total.intervals_partly_covered);
    const auto shard = catalog.meta("shard");
    if (shard && *shard != "0/1") std::printf("shard %s of an `ingest --shard` run\n", shard->c_str());
    if (catalog.meta("ingest_state") == kIngestStateRunning)
      std::printf("its ingest did not finish (killed, or still running): rerun it to complete the catalog\n");
    std::printf("%zu failures\n", failures.size());
    for (const auto& x : failures) std::printf("  %s: %s\n", x.path.c_str(), x.reason.c_str());
  }
  exit_status = kExitOk;
}

struct IntervalsArgs {
  std::string db_path;
  std::vector<std::string> speakers, splits;
  bool json = false;
};

void run_intervals(const IntervalsArgs& args, int& exit_status) {
  const Catalog catalog = Catalog::open_read_only(args.db_path);
  CatalogFilter filter;
  filter.speakers = args.speakers;
  filter.splits = args.splits;
  const auto intervals = catalog.intervals(filter);
  // A filter that matches nothing is a failure: a misspelt speaker is not an empty corpus.
  const bool nothing_matched = intervals.empty() && (!args.speakers.empty() || !args.splits.empty());
  const std::string nothing_text =
      "catalog intervals: no interval of the speakers and splits given in " + args.db_path + " (see `zsm-pipeline catalog stats`)";
  if (args.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& iv : intervals)
      rows.push_back({{"interval_id", iv.interval_id}, {"speaker", iv.speaker}, {"split", iv.split}, {"frames", iv.frames},
                      {"seconds", static_cast<double>(iv.frames) / kPatsFps}, {"text", iv.has_bert}, {"path", iv.path}});
    nlohmann::json j{{"ok", !nothing_matched}, {"db", args.db_path}, {"intervals", rows}};
    if (nothing_matched) j["error"] = nothing_text;
    std::cout << json_text(j) << std::endl;
  } else {
    std::printf("%-16s %-24s %-6s %8s %5s  %s\n", "interval", "speaker", "split", "seconds", "text", "file (in the corpus)");
    for (const auto& iv : intervals)
      std::printf("%s %s %-6s %8.1f %5s  %s\n", padded_column(iv.interval_id, 16).c_str(), padded_column(iv.speaker, 24).c_str(), iv.split.c_str(),
                  static_cast<double>(iv.frames) / kPatsFps, iv.has_bert ? "yes" : "no", iv.path.c_str());
  }
  if (nothing_matched) {
    log_error(nothing_text);
    exit_status = kExitFailures;
    return;
  }
  exit_status = kExitOk;
}

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  bool json = false;
};

void run_merge(const MergeArgs& args, int& exit_status) {
  const CatalogMergeReport r = merge_catalog_shards(args.shards, args.out);
  log_info("catalog merge: " + counted(r.shards, "shard") + " -> " + args.out + ": " + counted(r.intervals, "interval") + ", " +
           counted(r.segments, "segment") + ", " + counted(r.speakers, "speaker") + ", " +
           counted(r.failures, "failure") + " (corpus " + r.corpus_root + ")");
  if (args.json)
    std::cout << json_text(nlohmann::json{{"ok", true},
                                          {"out", args.out},
                                          {"shards", r.shards},
                                          {"intervals", r.intervals},
                                          {"segments", r.segments},
                                          {"speakers", r.speakers},
                                          {"failures", r.failures},
                                          {"corpus_root", r.corpus_root}})
              << std::endl;
  exit_status = kExitOk;
}

}  // namespace

void add_catalog_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("catalog", "Inspect a catalog written by `zsm-pipeline ingest`");
  cmd->require_subcommand(1);
  auto args = std::make_shared<StatsArgs>();
  auto* stats = cmd->add_subcommand(
      "stats", "Per speaker and split: intervals, segments and seconds; and the failures of the last ingest");
  stats->add_option("--db", args->db_path, "Catalog database")->required();
  stats->add_flag("--json", args->json, "Print one JSON object on stdout");
  stats->callback([args, &exit_status] { run_stats(*args, exit_status); });

  auto list_args = std::make_shared<IntervalsArgs>();
  auto* list = cmd->add_subcommand("intervals", "One line per interval (id, speaker, split, seconds, text, file relative to the corpus root): the ids that synthesize, "
                                                "evaluate and study take");
  list->add_option("--db", list_args->db_path, "Catalog database")->required();
  list->add_option("--speaker", list_args->speakers, "Only these speakers (repeat, or comma-separated)")->delimiter(',');
  list->add_option("--split", list_args->splits, "Only these splits: train, dev, test (repeat, or comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember({"train", "dev", "test"}));
  list->add_flag("--json", list_args->json, "Print one JSON object on stdout");
  list->callback([list_args, &exit_status] { run_intervals(*list_args, exit_status); });

  auto merge_args = std::make_shared<MergeArgs>();
  auto* merge = cmd->add_subcommand(
      "merge",
      "Merge the shard catalogs of one `ingest --shard I/N` run (all N of them, each once) into one catalog equal to "
      "a single ingest of the corpus. Refused, naming the file, for an incomplete shard (a killed ingest: rerun it), "
      "a shard given twice or missing, or shards of another corpus, partition or settings. OUT is replaced when the "
      "merge is complete");
  merge->add_option("shards", merge_args->shards, "The shard catalogs (SHARD.db ...)")->required()->check(CLI::ExistingFile);
  merge->add_option("--out", merge_args->out, "Merged catalog to write (replaced)")->required();
  merge->add_flag("--json", merge_args->json, "Print one JSON object on stdout");
  merge->callback([merge_args, &exit_status] { run_merge(*merge_args, exit_status); });
}

}  // namespace zsm::cli
