#include "pipeline/style_build_graph.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/log.h"
#include "core/text_case.h"
#include "model/zsmstm_runner.h"
#include "nodes/segment_features_node.h"
#include "nodes/segment_style_node.h"
#include "storage/catalog.h"
#include "pipeline/style_bank_rows.h"
#include "storage/style_bank.h"

namespace zsm {

namespace fs = std::filesystem;

namespace {

// Whole intervals per job until a job holds about `batch` segments.
std::vector<StyleBuildJob> make_jobs(const std::vector<StyleBuildInterval>& intervals, std::size_t batch) {
  std::vector<StyleBuildJob> jobs;
  StyleBuildJob job;
  std::size_t segments = 0;
  for (const auto& iv : intervals) {
    job.intervals.push_back(iv);
    segments += iv.first_frames.size();
    if (segments >= batch) {
      job.index = jobs.size();
      jobs.push_back(std::move(job));
      job = {};
      segments = 0;
    }
  }
  if (!job.intervals.empty()) {
    job.index = jobs.size();
    jobs.push_back(std::move(job));
  }
  return jobs;
}

}  // namespace

bool StyleBuildReport::ok() const {
  if (!problems.empty() || segments_failed > 0) return false;
  for (const auto& s : speakers)
    if (!s.written) return false;
  return true;
}

StyleBuildReport run_style_build(const StyleBuildOptions& options) {
  namespace flow = tbb::flow;
  const auto start = std::chrono::steady_clock::now();
  Catalog catalog = Catalog::open_read_only(options.db_path);
  if (!options.corpus_root.empty()) catalog.set_corpus_root(options.corpus_root);
  catalog.corpus_root();  // InputError now, before any work, when the corpus has moved
  const ZsmstmRunner runner(options.model_path);
  const CheckpointInfo& info = runner.info();
  const StyleBankModel model{info.content_hash, style_modalities_to_string(info.style_modalities), runner.style_dim()};
  // An existing bank is checked before anything is read; a new one is created only when there is
  // something to write into it.
  std::optional<StyleBank> bank;
  if (fs::exists(options.bank_path)) {
    bank.emplace(StyleBank::open(options.bank_path));
    bank->require_model(model.checkpoint_hash, model.style_modalities);
    if (options.shard.whole()) bank->require_not_shard("a whole `style build` (without --shard)");
  }
  const std::set<std::string> seen = training_speakers(info);
  if (seen.empty())
    log_warn("style build: " + options.model_path + " names no training speakers: every speaker is marked unseen");

  StyleBuildReport report;
  report.bank = options.bank_path;
  report.checkpoint_hash = model.checkpoint_hash;
  report.style_modalities = model.style_modalities;
  report.style_dim = model.style_dim;
  report.shard = options.shard.label();

  // The selection: the segments text/bert covers wholly (the style encoder reads text), of intervals
  // with every input the encoder reads.
  CatalogFilter filter;
  filter.splits = options.splits;
  filter.speakers = options.speakers;
  const auto in_catalog = catalog.speakers();
  for (const auto& s : options.speakers)
    if (std::find(in_catalog.begin(), in_catalog.end(), s) == in_catalog.end())
      report.problems.push_back(options.db_path + ": no speaker " + s + " in the catalog");
  std::set<std::string> usable;
  for (const auto& iv : catalog.intervals(filter)) {
    if (iv.has_pose && iv.has_log_mel_400 && iv.has_bert && iv.text_frames >= static_cast<std::size_t>(info.config.segment_frames))
      usable.insert(iv.interval_id);
    else
      ++report.intervals_without_text;
  }
  std::size_t all_segments = 0;  // of this shard
  for (const auto& seg : catalog.segments(filter)) all_segments += options.shard.owns(seg.interval_id) ? 1 : 0;
  CatalogFilter text_filter = filter;
  text_filter.with_text = true;
  const auto segments = catalog.segments(text_filter);
  std::vector<StyleBuildInterval> work;
  std::map<std::string, StyleSpeakerPlan> plan;
  bool any_selected = false;  // of the whole selection, whatever the shard
  // Sharded: the model, then every selected segment whatever the shard; its hash names the build,
  // so shards of two checkpoints never merge.
  std::string selection = options.shard.whole() ? "" : model.checkpoint_hash + '\n' + model.style_modalities + '\n';
  {
    std::map<std::string, StyleBuildInterval> by_interval;  // ordered like the catalog: speaker, interval
    std::vector<std::string> order;
    for (const auto& seg : segments) {
      if (!usable.count(seg.interval_id)) continue;
      any_selected = true;
      if (!options.shard.whole())
        selection += seg.speaker + '\t' + seg.interval_id + '\t' + std::to_string(seg.first_frame) + '\t' + seg.split + '\n';
      if (!options.shard.owns(seg.interval_id)) continue;
      ++report.segments_selected;
      auto [it, added] = by_interval.try_emplace(seg.interval_id);
      if (added) {
        it->second = {seg.speaker, seg.split, seg.interval_id, catalog.resolve_path(seg.path), {}};
        order.push_back(seg.interval_id);
      }
      it->second.first_frames.push_back(seg.first_frame);
      auto& p = plan[seg.speaker];
      p.condition = seen.count(seg.speaker) ? "seen" : "unseen";
      p.origin = "catalog";
      ++p.source_segments;
    }
    if (!options.shard.whole() && any_selected) {
      // The shard's record goes in before any vector: a killed run leaves it incomplete.
      StyleBankBuildRecord record;
      record.shard = options.shard.label();
      record.selection = hash_bytes(selection.data(), selection.size());
      std::string splits, speakers;
      for (const auto& x : options.splits) splits += (splits.empty() ? "" : ",") + x;
      for (const auto& x : options.speakers) speakers += (speakers.empty() ? "" : ",") + x;
      record.settings = "catalog " + options.db_path + ", split " + (splits.empty() ? "all" : splits) + ", speakers " +
                        (speakers.empty() ? "all" : speakers);
      for (const auto& [speaker, p] : plan) record.plan.emplace_back(speaker, StyleBankShardPlanEntry{p.condition, p.source_segments});
      if (!bank) bank.emplace(StyleBank::open(options.bank_path));
      bank->begin_sharded_build(record);
    }
    for (auto it = plan.begin(); it != plan.end();) {
      const auto have = bank ? bank->speaker(it->first) : std::nullopt;
      if (have && bank->source_segments(it->first) == it->second.source_segments && have->origin == "catalog") {
        report.skipped.push_back(it->first);
        it = plan.erase(it);
      } else if (have && have->origin != "catalog") {
        // Enrolled by `style add` from a folder (a zero-shot speaker): not rebuilt from the catalog
        // unasked, as `style add` does not replace without --replace.
        const std::string why = it->first + " is in the bank from `style add` (" + have->origin +
                                "): left as it is; `style remove " + it->first + "` first to build it from the catalog";
        if (options.speakers.empty())
          report.skipped.push_back(it->first), log_info("style build: " + why);
        else
          report.problems.push_back(why);
        it = plan.erase(it);
      } else {
        if (have)  // from the catalog, of another selection (another --split, a grown catalog): rebuilt, and said
          report.replaced.push_back(it->first + ": in the bank from " + std::to_string(bank->source_segments(it->first)) +
                                    " catalog segments, rebuilt from this selection's " +
                                    std::to_string(it->second.source_segments));
        ++it;
      }
    }
    for (const auto& r : report.replaced) log_warn("style build: " + r);
    for (const auto& id : order) {
      auto& iv = by_interval[id];
      if (plan.count(iv.speaker)) work.push_back(std::move(iv));
    }
  }
  report.segments_without_text = all_segments - report.segments_selected;
  if (report.intervals_without_text || report.segments_without_text)
    log_info("style build: " + counted(report.segments_without_text, "catalog segment") + " left out (" +
             counted(report.intervals_without_text, "interval") + " without text/bert): the style encoder reads text");
  if (!report.skipped.empty())
    log_info("style build: " + counted(report.skipped.size(), "speaker") + " already in " + options.bank_path +
             " with this model: skipped");
  if (plan.empty() && report.skipped.empty() && report.problems.empty() && (options.shard.whole() || !any_selected))
    throw InputError(options.db_path, "has no segments with text for the chosen speakers and splits (run `zsm-pipeline ingest` first)");

  if (plan.empty()) {  // every chosen speaker is already in the bank (or none was found, or the shard has none)
    if (!options.shard.whole() && any_selected) bank->finish_sharded_build(0);
    if (bank) StyleBankRows::refresh(*bank);  // a killed run may have left it stale
    for (const auto& p : report.problems) log_warn("style build: " + p);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

  std::size_t total = 0;
  for (const auto& [speaker, p] : plan) total += p.source_segments;
  log_info("style build: " + counted(total, "segment") + " of " + counted(plan.size(), "speaker") + " -> " +
           options.bank_path + " (checkpoint " + model.checkpoint_hash + ", style from " + model.style_modalities + ")");

  std::unique_ptr<ProgressBar> progress;
  if (options.progress && total > 0) progress = std::make_unique<ProgressBar>("style build", total);
  std::vector<StyleBuildJob> jobs = make_jobs(work, options.batch);
  const std::size_t loaders = std::max<std::size_t>(1, options.jobs);
  const SegmentFeaturesNode features_body(info.config);
  const SegmentStyleNode style_body(runner, options.batch);
  if (!bank) bank.emplace(StyleBank::open(options.bank_path));  // created here: there is something to write
  StyleBankWriterNode writer_body(*bank, model, plan, options.vectors_per_transaction, progress.get());
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, loaders + 1);
    flow::graph g;
    std::size_t next = 0;
    flow::input_node<StyleBuildJob> source(g, [&](tbb::flow_control& fc) -> StyleBuildJob {
      if (next == jobs.size()) {
        fc.stop();
        return {};
      }
      return std::move(jobs[next++]);
    });
    flow::limiter_node<StyleBuildJob> in_flight(g, kStyleJobsInFlight);
    flow::function_node<StyleBuildJob, StyleBuildSegments> features(g, loaders, features_body);
    flow::function_node<StyleBuildSegments, StyleBuildVectors> style(g, flow::serial, style_body);
    flow::function_node<StyleBuildVectors, flow::continue_msg> writer(g, flow::serial, [&](StyleBuildVectors v) {
      writer_body(std::move(v));
      return flow::continue_msg{};
    });
    flow::make_edge(source, in_flight);
    flow::make_edge(in_flight, features);
    flow::make_edge(features, style);
    flow::make_edge(style, writer);
    flow::make_edge(writer, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  writer_body.flush();
  if (progress) progress->finish();

  const StyleWriteTally& tally = writer_body.tally();
  for (const auto& [speaker, r] : tally.speakers) {
    report.speakers.push_back(r);
    report.segments_failed += r.segments_failed;
  }
  report.vectors_written = tally.vectors_written;
  report.transactions = tally.transactions;
  if (!options.shard.whole()) bank->finish_sharded_build(report.segments_failed);
  StyleBankRows::refresh(*bank);  // so that the first segment query maps the rows file
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& p : report.problems) log_warn("style build: " + p);
  char timing[32];
  std::snprintf(timing, sizeof timing, "%.1f s", report.seconds);
  log_info("style build: " + counted(report.vectors_written, "vector") + " of " + counted(report.speakers.size(), "speaker") +
           " written, " + std::to_string(report.skipped.size()) + " skipped, " +
           counted(report.segments_failed, "segment") + " failed, in " + timing);
  return report;
}

nlohmann::json style_build_report_json(const StyleBuildReport& r) {
  nlohmann::json speakers = nlohmann::json::array();
  for (const auto& s : r.speakers)
    speakers.push_back({{"speaker", s.speaker},
                        {"condition", s.condition},
                        {"source_segments", s.source_segments},
                        {"vectors", s.vectors},
                        {"segments_failed", s.segments_failed},
                        {"written", s.written},
                        {"problems", s.problems}});
  return {{"bank", r.bank},
          {"shard", r.shard},
          {"checkpoint_hash", r.checkpoint_hash},
          {"style_modalities", r.style_modalities},
          {"style_dim", r.style_dim},
          {"vectors_written", r.vectors_written},
          {"segments_failed", r.segments_failed},
          {"transactions", r.transactions},
          {"intervals_without_text", r.intervals_without_text},
          {"segments_without_text", r.segments_without_text},
          {"skipped", r.skipped},
          {"replaced", r.replaced},
          {"problems", r.problems},
          {"seconds", r.seconds},
          {"ok", r.ok()},
          {"speakers", speakers}};
}

}  // namespace zsm
