// zsm-pipeline style build|merge|add|list|show|query|remove|export|map --bank BANK [--json]
// The style bank (storage/style_bank.h): build it from a catalog (pipeline/style_build_graph.h),
// enrol a speaker zero-shot from a folder (pipeline/style_add.h), and inspect and query it
// (pipeline/style_queries.h, style_export.h, style_map.h). Text on stdout, or one JSON object with
// --json; logs on stderr. Exit 0: all done, 1: a runtime error or an incomplete build, 2: usage.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "cli/file_name_validators.h"
#include "cli/shard_option.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/output_over_input.h"
#include "core/text_case.h"
#include "core/text_columns.h"
#include "media/npy.h"
#include "model/checkpoint_info.h"
#include "model/trainer.h"
#include "pipeline/style_add.h"
#include "pipeline/style_bank_merge.h"
#include "pipeline/style_bank_rows.h"
#include "pipeline/style_build_graph.h"
#include "pipeline/style_export.h"
#include "pipeline/style_map.h"
#include "pipeline/style_queries.h"
#include "storage/catalog.h"
#include "storage/style_bank.h"

namespace zsm::cli {
namespace {

// Options every reading subcommand shares.
struct BankArgs {
  std::string bank;
  std::string model;  // optional: refuse a bank of another checkpoint
  bool json = false;
};

void add_bank_options(CLI::App* cmd, BankArgs& a, bool with_model = true) {
  cmd->add_option("--bank", a.bank, "Style bank file (SQLite), written by `style build` or `style add`")->required();
  if (with_model)
    cmd->add_option("--model", a.model,
                    "Checkpoint the caller expects the bank to be built with: refused when it is another one");
  cmd->add_flag("--json", a.json, "Print one JSON object on stdout");
}

StyleBank open_bank(const BankArgs& a, const std::string& reader) {
  StyleBank bank = StyleBank::open_read_only(a.bank);
  if (reader != "style list") warn_if_style_bank_shard(bank, reader);  // list says it in its output
  if (!a.model.empty()) {
    const CheckpointInfo info = read_checkpoint_info(a.model);
    bank.require_model(info.content_hash, style_modalities_to_string(info.style_modalities));
  }
  return bank;
}

// Every --json object says "ok", as the exit status: a report that carries its own keeps it
// (build, add); the others are printed on success only (a failure throws before).
void print(nlohmann::json j) {
  if (!j.contains("ok")) j["ok"] = true;
  std::cout << json_text(j) << std::endl;
}

std::string fixed(double x, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// ---- build ----
struct BuildArgs {
  StyleBuildOptions options;
  std::string split = "all";
  std::string shard;  // --shard I/N|slurm
  int threads = 0;
  bool json = false;
};

void run_build(const BuildArgs& a, int& exit_status) {
  StyleBuildOptions o = a.options;
  const auto shard = resolve_shard_option(a.shard, "style build");
  if (!shard) {
    exit_status = kExitUsage;
    return;
  }
  o.shard = *shard;
  if (a.split != "all") o.splits = {a.split};
  o.progress = stderr_is_terminal();
  set_torch_threads(a.threads);
  const StyleBuildReport r = run_style_build(o);
  for (const auto& s : r.speakers)
    for (const auto& p : s.problems) log_warn("style build: " + s.speaker + ": " + p);
  if (a.json) print(style_build_report_json(r));
  else std::cout << o.bank_path << std::endl;  // the path written, as every command gives it
  exit_status = r.ok() ? kExitOk : kExitFailures;
}

// ---- merge ----
struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  bool json = false;
};

void run_merge(const MergeArgs& a, int& exit_status) {
  const StyleBankMergeReport r = merge_style_bank_shards(a.shards, a.out);
  log_info("style merge: " + counted(r.shards, "shard") + " -> " + r.out + ": " + counted(r.speakers, "speaker") + ", " +
           counted(r.vectors, "vector") +
           (r.segments_failed ? ", " + counted(r.segments_failed, "segment") + " failed in the shards' builds" : std::string()));
  if (a.json) print(style_bank_merge_json(r));
  else std::cout << r.out << std::endl;
  exit_status = kExitOk;
}

// ---- add ----
struct AddArgs {
  StyleAddOptions options;
  int threads = 0;
  bool json = false;
};

void run_add(const AddArgs& a, int& exit_status) {
  set_torch_threads(a.threads);
  const StyleAddReport r = run_style_add(a.options);
  log_info("style add: " + r.speaker + " (" + r.condition + ", " + counted(r.segments, "segment") + ") " +
           (r.replaced ? "replaced in " : "written to ") + r.bank);
  if (a.json) print(style_add_report_json(r));
  else std::cout << r.bank << std::endl;
  exit_status = r.problems.empty() ? kExitOk : kExitFailures;
}

// ---- list ----
void run_list(const BankArgs& a, int& exit_status) {
  const StyleBank bank = open_bank(a, "style list");
  const auto speakers = bank.speakers();
  const auto record = bank.build_record();
  nlohmann::json shard = nullptr;  // a whole bank
  if (record) shard = {{"shard", record->shard}, {"complete", record->complete}, {"segments_failed", record->segments_failed}};
  if (a.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : speakers)
      list.push_back({{"speaker", s.speaker},
                      {"condition", s.condition},
                      {"origin", s.origin},
                      {"segments", s.segments},
                      {"spread", s.spread}});
    print({{"bank", bank.path()},
           {"checkpoint_hash", bank.checkpoint_hash()},
           {"style_modalities", bank.style_modalities()},
           {"style_dim", bank.style_dim()},
           {"vectors", bank.vector_count()},
           {"shard", shard},
           {"speakers", list}});
  } else {
    std::printf("%s: %zu speakers, %zu vectors of %zu values, checkpoint %s, style from %s\n", bank.path().c_str(),
                speakers.size(), bank.vector_count(), bank.style_dim(),
                bank.checkpoint_hash().empty() ? "(none yet)" : bank.checkpoint_hash().c_str(),
                bank.style_modalities().empty() ? "-" : bank.style_modalities().c_str());
    if (record)
      std::printf("shard %s of a sharded `style build` (%s): speakers hold this shard's segments only; merge the shards "
                  "with `style merge`\n",
                  record->shard.c_str(), record->complete ? "complete" : "incomplete: killed or still running");
    if (!speakers.empty()) std::printf("%-24s %-9s %9s %9s  %s\n", "speaker", "condition", "segments", "spread", "origin");
    for (const auto& s : speakers)
      std::printf("%s %-9s %9zu %9.4f  %s\n", padded_column(s.speaker, 24).c_str(), s.condition.c_str(), s.segments, s.spread, s.origin.c_str());
  }
  exit_status = kExitOk;
}

// ---- show ----
struct ShowArgs {
  BankArgs bank;
  std::string speaker;
  std::size_t k = 5;
};

void run_show(const ShowArgs& a, int& exit_status) {
  const StyleBank bank = open_bank(a.bank, "style show");
  require_speakers(bank);
  StyleQuery q;
  q.speaker = a.speaker;
  q.k = a.k;
  const StyleQueryResult nearest = query_style_bank(bank, q);  // InputError for an unknown speaker
  const StyleBankSpeaker s = *bank.speaker(a.speaker);
  if (a.bank.json) {
    nlohmann::json near = nlohmann::json::array();
    for (const auto& m : nearest.matches) near.push_back(style_match_json(m, false));
    print({{"bank", bank.path()},
           {"checkpoint_hash", bank.checkpoint_hash()},
           {"speaker", s.speaker},
           {"condition", s.condition},
           {"origin", s.origin},
           {"segments", s.segments},
           {"spread", s.spread},
           {"mean", s.mean},
           {"nearest", near}});
  } else {
    std::printf("%s (%s): %zu segments from %s, spread %.4f (RMS distance of its vectors to the mean)\n", s.speaker.c_str(),
                s.condition.c_str(), s.segments, s.origin.c_str(), s.spread);
    std::printf("checkpoint %s, style from %s\n", bank.checkpoint_hash().c_str(), bank.style_modalities().c_str());
    std::printf("mean (%zu values):", s.mean.size());
    for (const float x : s.mean) std::printf(" %.5g", static_cast<double>(x));
    std::printf("\nnearest speakers (cosine of the means):\n");
    for (std::size_t i = 0; i < nearest.matches.size(); ++i)
      std::printf("  %2zu. %-24s %-7s %s\n", i + 1, nearest.matches[i].speaker.c_str(), nearest.matches[i].condition.c_str(),
                  fixed(nearest.matches[i].score).c_str());
  }
  exit_status = kExitOk;
}

// ---- query ----
struct QueryArgs {
  BankArgs bank;
  StyleQuery query;
  std::string vector_file;
};

std::vector<float> read_query_vector(const std::string& path) {
  const Array2D<float> a = read_npy_float32(path);
  if (a.rows != 1 && a.cols != 1)
    throw InputError(path, "holds a " + std::to_string(a.rows) + "x" + std::to_string(a.cols) +
                               " array; --vector needs one vector (shape (D,) or (1, D))");
  return a.values;
}

void run_query(QueryArgs a, int& exit_status) {
  if (!a.query.segment_speaker.empty() && a.query.segment.empty())
    throw CLI::ValidationError("--of", "names the speaker of a --segment; give it with --segment only");
  const StyleBank bank = open_bank(a.bank, "style query");
  if (!a.vector_file.empty()) {
    a.query.vector = read_query_vector(a.vector_file);
    a.query.vector_source = a.vector_file;
  }
  const StyleQueryResult r = query_style_bank(bank, a.query);
  if (r.matches.empty() && !a.query.condition.empty())
    log_warn("style query: no " + a.query.condition + " speaker in " + a.bank.bank + " to compare with (--condition " + a.query.condition + ")");
  if (a.bank.json) {
    print(style_query_json(r));
  } else {
    std::printf("%zu nearest %s to %s %s (cosine similarity), %s\n", r.matches.size(), r.over.c_str(), r.query_kind.c_str(),
                r.query_label.c_str(), r.bank.c_str());
    const bool seg = r.over == "segments";
    if (seg)
      std::printf("%4s %8s  %-24s %-9s %10s  %-24s %7s  %s\n", "rank", "score", "speaker", "condition", "vector_id", "interval_id",
                  "frame", "split");
    else
      std::printf("%4s %8s  %-24s %s\n", "rank", "score", "speaker", "condition");
    for (std::size_t i = 0; i < r.matches.size(); ++i) {
      const auto& m = r.matches[i];
      if (seg)
        std::printf("%4zu %8s  %s %-9s %10lld  %s %7zu  %s\n", i + 1, fixed(m.score).c_str(), padded_column(m.speaker, 24).c_str(),
                    m.condition.c_str(), static_cast<long long>(m.vector_id), padded_column(m.interval_id, 24).c_str(), m.first_frame,
                    m.split.c_str());
      else
        std::printf("%4zu %8s  %s %s\n", i + 1, fixed(m.score).c_str(), padded_column(m.speaker, 24).c_str(), m.condition.c_str());
    }
  }
  exit_status = kExitOk;
}

// ---- remove ----
struct RemoveArgs {
  BankArgs bank;
  std::string speaker;
};

void run_remove(const RemoveArgs& a, int& exit_status) {
  open_bank(a.bank, "style remove").require_not_shard("style remove");  // refused before writing
  StyleBank bank = StyleBank::open(a.bank.bank);
  const auto s = bank.speaker_entry(a.speaker);  // a damaged one can be removed
  if (!s) throw InputError(a.bank.bank, "has no speaker " + a.speaker + " (`style list` shows those it holds)");
  bank.remove_speaker(a.speaker);
  StyleBankRows::refresh(bank);
  log_info("style remove: " + a.speaker + " (" + counted(s->segments, "vector") + ") removed from " + a.bank.bank);
  if (a.bank.json)
    print({{"bank", a.bank.bank}, {"removed", a.speaker}, {"vectors", s->segments}, {"speakers_left", bank.speakers().size()}});
  else
    std::cout << a.bank.bank << std::endl;
  exit_status = kExitOk;
}

// ---- export ----
struct ExportArgs {
  BankArgs bank;
  std::string out;
};

void run_export(const ExportArgs& a, int& exit_status) {
  const StyleBank bank = open_bank(a.bank, "style export");
  const StyleExportReport r = export_style_bank(bank, a.out);
  log_info("style export: " + counted(r.vectors, "vector") + " of " + counted(r.speakers, "speaker") + " -> " +
           r.npy_path + ", " + r.csv_path);
  if (a.bank.json) print(style_export_json(r));
  else std::cout << r.npy_path << "\n" << r.csv_path << "\n" << r.json_path << std::endl;
  exit_status = kExitOk;
}

// ---- map ----
struct MapArgs {
  BankArgs bank;
  std::string out;
  int width = 1200, height = 900;
};

void run_map(const MapArgs& a, int& exit_status) {
  refuse_output_over_inputs(a.out, {{"style bank", a.bank.bank}});
  const StyleBank bank = open_bank(a.bank, "style map");
  const StyleMapReport r = write_style_map(bank, a.out, a.width, a.height);
  log_info("style map: " + counted(r.points, "segment vector") + " of " + counted(r.speakers, "speaker") + " (" +
           std::to_string(r.unseen_speakers) + " unseen) -> " + r.png + " (PC1+PC2: " +
           fixed(100 * (r.variance_explained[0] + r.variance_explained[1]), 0) + "% of the variance)");
  if (a.bank.json) print(style_map_json(r));
  else std::cout << r.png << std::endl;
  exit_status = kExitOk;
}

}  // namespace

void add_style_command(CLI::App& app, int& exit_status) {
  auto* style = app.add_subcommand(
      "style",
      "The style bank: an SQLite file of one checkpoint's style vectors (per segment, and per speaker their mean and "
      "spread). Build it from a catalog, enrol unseen speakers zero-shot from a folder, list, show, query, remove, "
      "export and map it.");
  style->require_subcommand(1);

  {
    auto a = std::make_shared<BuildArgs>();
    auto* cmd = style->add_subcommand(
        "build",
        "Style vectors of the catalog's segments (those with text, speech and pose) through the checkpoint's style "
        "encoder, into the bank: a oneTBB flow graph, whole speakers per transaction. Rerunnable: speakers already "
        "there with this checkpoint and the same segments are skipped, so a killed build resumes. Exit 0: every "
        "speaker written whole; 1: some segments or speakers failed (listed).");
    cmd->add_option("--db", a->options.db_path, "Catalog written by `zsm-pipeline ingest`")->required();
    cmd->add_option("--model", a->options.model_path, "Checkpoint written by `zsm-pipeline train`")->required();
    cmd->add_option("--bank", a->options.bank_path, "Style bank to create or complete")->required();
    cmd->add_option("--corpus-root", a->options.corpus_root,
                    "Where the catalogued corpus is now, when it moved without its catalog (default: the folder ingest "
                    "recorded, else the same place relative to the catalog)");
    cmd->add_option("--split", a->split, "Segments of this split only")
        ->check(CLI::IsMember({"train", "dev", "test", "all"}))
        ->capture_default_str();
    cmd->add_option("--speakers", a->options.speakers, "Comma-separated speakers (default: all of the catalog)")->delimiter(',');
    cmd->add_option("--batch", a->options.batch, "Segments per style-encoder call")->capture_default_str()->check(at_least_one());
    cmd->add_option("--jobs,-j", a->options.jobs, "Intervals read in parallel")->capture_default_str()->check(thread_count());
    cmd->add_option("--vectors-per-transaction", a->options.vectors_per_transaction,
                    "Complete speakers are written together until a transaction holds about this many vectors")
        ->capture_default_str()
        ->check(at_least_one());
    cmd->add_option("--threads", a->threads, "libtorch threads (default: all cores)")->check(thread_count());
    add_shard_option(*cmd, a->shard);
    cmd->add_flag("--json", a->json, "Print the report as one JSON object on stdout");
    cmd->callback([a, &exit_status] { run_build(*a, exit_status); });
  }
  {
    auto a = std::make_shared<MergeArgs>();
    auto* cmd = style->add_subcommand(
        "merge",
        "Merge the shard banks of one `style build --shard I/N` run (all N of them, each once) into one bank equal to "
        "a whole build: every speaker's vectors, and its mean and spread computed again over all of them. Refused, "
        "naming the file, for an incomplete shard (a killed build: rerun it), a shard given twice or missing, or "
        "shards of another build (catalog, options, checkpoint). OUT is replaced when the merge is complete, unless it "
        "holds speakers the shards do not (then refused: they would be lost)");
    cmd->add_option("shards", a->shards, "The shard banks (SHARD.bank ...)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", a->out, "Merged bank to write (replaced; a bank with other speakers is refused)")->required();
    cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
    cmd->callback([a, &exit_status] { run_merge(*a, exit_status); });
  }
  {
    auto a = std::make_shared<AddArgs>();
    auto* cmd = style->add_subcommand(
        "add",
        "Zero-shot enrolment: the style of one speaker read straight from a folder (a PATS folder, or a raw speaker "
        "folder of videos + OpenPose JSON), nothing trained. Marked unseen unless the checkpoint trained on that "
        "speaker. Exit 1 when some of the folder's files could not be used (the rest is written).");
    cmd->add_option("--bank", a->options.bank_path, "Style bank to add to (created when missing)")->required();
    cmd->add_option("--model", a->options.model_path, "Checkpoint written by `zsm-pipeline train` (the bank's)")->required();
    cmd->add_option("--from", a->options.from_dir, "PATS folder or raw speaker folder")->required();
    cmd->add_option("--speaker", a->options.speaker,
                    "Speaker to read from the folder and its name in the bank (default: the folder's only speaker)");
    cmd->add_option("--hop", a->options.hop, "Frames between segment starts (as `ingest --hop`, for equal segments)")
        ->default_val(kDefaultSegmentHop)
        ->check(at_least_one());
    cmd->add_option("--batch", a->options.batch, "Segments per style-encoder call")->capture_default_str()->check(at_least_one());
    cmd->add_flag("--replace", a->options.replace, "Replace a speaker of that name already in the bank");
    cmd->add_option("--threads", a->threads, "libtorch threads (default: all cores)")->check(thread_count());
    cmd->add_flag("--json", a->json, "Print the report as one JSON object on stdout");
    cmd->callback([a, &exit_status] { run_add(*a, exit_status); });
  }
  {
    auto a = std::make_shared<BankArgs>();
    auto* cmd = style->add_subcommand("list", "Speakers in the bank: seen/unseen, segment count, spread, origin; the checkpoint");
    add_bank_options(cmd, *a);
    cmd->callback([a, &exit_status] { run_list(*a, exit_status); });
  }
  {
    auto a = std::make_shared<ShowArgs>();
    auto* cmd = style->add_subcommand("show", "One speaker: its mean style vector, spread, and nearest speakers");
    cmd->add_option("speaker", a->speaker, "Speaker in the bank")->required();
    add_bank_options(cmd, a->bank);
    cmd->add_option("--k", a->k, "Nearest speakers shown")->capture_default_str()->check(at_least_one());
    cmd->callback([a, &exit_status] { run_show(*a, exit_status); });
  }
  {
    auto a = std::make_shared<QueryArgs>();
    auto* cmd = style->add_subcommand(
        "query",
        "The k speakers (their mean vectors) or, with --segments, the k segment vectors most similar to a speaker's "
        "mean, a segment's vector or a given vector, by cosine similarity (exact scan). The query's own speaker or "
        "vector is left out.");
    add_bank_options(cmd, a->bank);
    auto* what = cmd->add_option_group("query", "What to compare with (exactly one)");
    what->add_option("--speaker", a->query.speaker, "A speaker's mean style");
    what->add_option("--segment", a->query.segment, "A segment's vector: INTERVAL_ID:FIRST_FRAME, or a vector id (42, or #42 as styles name it)")
        ->check(CLI::Validator([](std::string& v) { return parse_segment_reference(v).problem; }, "SEGMENT"));
    what->add_option("--vector", a->vector_file, "A .npy file of one float vector of the bank's width")->check(CLI::ExistingFile);
    what->require_option(1);
    cmd->add_option("--of", a->query.segment_speaker, "With --segment: the speaker, when several hold that segment");
    cmd->add_option("--k", a->query.k, "Results")->capture_default_str()->check(at_least_one());
    cmd->add_flag("--segments", a->query.over_segments, "Rank segment vectors instead of speakers");
    cmd->add_option("--condition", a->query.condition, "Only matches of seen (trained-on) or unseen speakers")
        ->check(CLI::IsMember({"seen", "unseen"}));
    cmd->callback([a, &exit_status] { run_query(*a, exit_status); });
  }
  {
    auto a = std::make_shared<RemoveArgs>();
    auto* cmd = style->add_subcommand("remove", "Remove a speaker and its vectors from the bank");
    cmd->add_option("speaker", a->speaker, "Speaker in the bank")->required();
    add_bank_options(cmd, a->bank);
    cmd->callback([a, &exit_status] { run_remove(*a, exit_status); });
  }
  {
    auto a = std::make_shared<ExportArgs>();
    auto* cmd = style->add_subcommand(
        "export",
        "Write the bank's vectors for other tools: OUT/vectors.npy (float32 [N, D]), OUT/vectors.csv (one row per "
        "vector: vector_id,speaker,condition,interval_id,first_frame,split), OUT/bank.json (checkpoint, width)");
    add_bank_options(cmd, a->bank);
    cmd->add_option("--out", a->out, "Folder to write (created when missing)")->required();
    cmd->callback([a, &exit_status] { run_export(*a, exit_status); });
  }
  {
    auto a = std::make_shared<MapArgs>();
    auto* cmd = style->add_subcommand(
        "map",
        "PNG of the bank's segment vectors in 2-D (PCA), coloured by speaker, seen as discs and unseen as triangles, "
        "with a legend: whether styles separate, at a glance (drawn with OpenCV)");
    add_bank_options(cmd, a->bank);
    cmd->add_option("--out", a->out, "PNG file to write, e.g. map.png")
        ->required()
        ->check(extension_in({".png"}, "the map is a PNG: name it .png"));
    cmd->add_option("--width", a->width, "Image width in pixels (600 or more: the legend and labels need it)")->capture_default_str()->check(CLI::Range(600, 8000));
    cmd->add_option("--height", a->height, "Image height in pixels (450 or more)")->capture_default_str()->check(CLI::Range(450, 8000));
    cmd->callback([a, &exit_status] { run_map(*a, exit_status); });
  }
}

}  // namespace zsm::cli
