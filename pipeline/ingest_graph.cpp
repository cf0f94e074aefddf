#include "pipeline/ingest_graph.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/log.h"
#include "nodes/interval_read_node.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

IngestReport run_pats_ingest(const IngestOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.hop == 0) throw Error("--hop must be at least 1 frame");
  const std::size_t jobs =
      options.jobs ? options.jobs : static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));

  PatsCorpusListing listing = list_pats_corpus(options.root);
  Catalog catalog = Catalog::open(options.db_path);
  const auto catalogued = catalog.file_stamps();
  log_debug("ingest: " + std::to_string(listing.items.size()) + " interval files to check in " + options.root +
           " (" + std::to_string(catalogued.size()) + " already catalogued, " + std::to_string(jobs) + " jobs)");

  std::unique_ptr<ProgressBar> progress;
  if (options.progress) progress = std::make_unique<ProgressBar>("ingest", listing.items.size());
  CatalogWriterNode writer(catalog, options.hop, options.batch_size, progress.get(), listing.failures.size());
  const IntervalReadNode reader(&catalogued, options.hop);

  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs);
    tbb::flow::graph g;
    std::size_t next = 0;
    tbb::flow::input_node<PatsWorkItem> source(g, [&](tbb::flow_control& fc) -> PatsWorkItem {
      if (next >= listing.items.size()) {
        fc.stop();
        return {};
      }
      return listing.items[next++];
    });
    tbb::flow::limiter_node<PatsWorkItem> in_flight(g, kInFlightPerJob * jobs);
    tbb::flow::function_node<PatsWorkItem, IntervalOutcome> read_validate(g, jobs, reader);
    tbb::flow::function_node<IntervalOutcome, tbb::flow::continue_msg> catalog_writer(
        g, tbb::flow::serial, [&writer](IntervalOutcome outcome) {
          writer(std::move(outcome));
          return tbb::flow::continue_msg{};
        });
    tbb::flow::make_edge(source, in_flight);
    tbb::flow::make_edge(in_flight, read_validate);
    tbb::flow::make_edge(read_validate, catalog_writer);
    tbb::flow::make_edge(catalog_writer, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  writer.flush();
  if (progress) progress->finish();

  const IngestTally& tally = writer.tally();
  IngestReport report;
  report.failures = listing.failures;
  report.failures.insert(report.failures.end(), tally.failures.begin(), tally.failures.end());
  report.notes = tally.notes;
  report.intervals_ok = tally.catalogued + tally.unchanged;
  report.intervals_unchanged = tally.unchanged;
  report.intervals_failed = report.failures.size();
  report.intervals_skipped = listing.skipped_ids.size();
  report.transform_rows_without_file = listing.transform_rows_without_file;
  report.jobs = jobs;

  const std::string root_abs = std::filesystem::absolute(options.root).lexically_normal().string();
  catalog.finish_ingest(tally.good_ids, report.failures,
                        {{"corpus_root", root_abs}, {"hop", std::to_string(options.hop)}});
  report.segments = catalog.segment_count();
  report.speakers = catalog.speakers().size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace zsm
