#include "pipeline/ingest_graph.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/process_pool.h"
#include "core/text_case.h"
#include "ingest_worker/program.h"
#include "ingest_worker/protocol.h"
#include "nodes/interval_read_node.h"
#include "ingest_worker/interval_worker_read_node.h"
#include "storage/pats_corpus_listing.h"
#include "storage/sqlite_db.h"

namespace zsm {
namespace {

void warn_reading_in_process(const std::string& why) {
  log_warn("ingest: " + why +
           "; reading the files in this process instead (same catalog, but HDF5's one lock keeps --jobs from "
           "speeding it up)");
}

// `jobs` zsm-ingest-worker processes, started (call ready_or_null before use), or null with a
// warning saying why they cannot be: ingest then reads in this process, with the same results.
std::unique_ptr<ProcessPool> start_read_workers(const IngestOptions& options, std::size_t jobs) {
  if (options.read_in != IngestOptions::ReadIn::kWorkerProcesses) return nullptr;
  try {
    ProcessPool::Options p;
    p.program = options.worker_program.empty() ? locate_ingest_worker() : options.worker_program;
    p.workers = jobs;
    p.hello = kIntervalReadHello;
    p.reply_timeout = std::chrono::seconds(options.worker_timeout_seconds);
    if (options.requests_per_worker > 0) p.requests_per_worker = options.requests_per_worker;
    return std::make_unique<ProcessPool>(std::move(p));
  } catch (const Error& e) {
    warn_reading_in_process(e.what());
    return nullptr;
  }
}

// The pool once every worker has said hello, or null with the same warning.
std::unique_ptr<ProcessPool> ready_or_null(std::unique_ptr<ProcessPool> pool) {
  if (!pool) return nullptr;
  try {
    pool->wait_until_ready();
    return pool;
  } catch (const Error& e) {
    warn_reading_in_process(e.what());
    return nullptr;
  }
}

// A message of the graph: the listing's items [begin, end).
struct ItemRange {
  std::size_t begin = 0, end = 0;
};
using Outcomes = IntervalWorkerReadNode::Outcomes;

}  // namespace

void check_catalog_for_ingest(const std::string& db_path, const std::string& corpus_root) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(db_path, ec))
    throw InputError(db_path, "is a folder: --db is the catalog's file (e.g. " + (fs::path(db_path) / "catalog.db").string() + ")");
  const fs::path parent = fs::absolute(db_path).parent_path();
  if (!fs::is_directory(parent, ec)) throw InputError(db_path, "cannot be created: its folder " + parent.string() + " does not exist");
  if (!fs::exists(db_path, ec) || fs::file_size(db_path, ec) == 0) return;  // new, or made empty (mktemp): ingest creates it
  try {  // an SQLite file with no table yet (a first ingest killed while it made the schema): ingest creates it
    const SqliteDb db(db_path, SqliteDb::Mode::kReadOnly);
    if (db.query_int("SELECT count(*) FROM sqlite_master") == 0) return;
  } catch (const Error&) {
  }
  const Catalog catalog = Catalog::open_read_only(db_path);  // refuses a style bank, any other file
  const auto recorded = catalog.meta("corpus_root");
  const std::string root = fs::absolute(corpus_root).lexically_normal().string();
  if (!recorded || recorded->empty() || *recorded == root) return;
  if (!fs::exists(fs::path(*recorded) / kIntervalsCsvName, ec) || fs::equivalent(*recorded, root, ec)) return;  // moved, or the same
  const std::size_t intervals = catalog.intervals().size();
  if (intervals == 0) return;
  throw InputError(db_path, "is the catalog of the corpus " + *recorded + " (" + counted(intervals, "interval") +
                                "), which is still there: an ingest of " + root +
                                " would replace its intervals; give this corpus its own --db (or remove the catalog to rebuild it)");
}

IngestReport run_pats_ingest(const IngestOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.hop == 0) throw Error("--hop must be at least 1 frame");
  const std::size_t jobs =
      options.jobs ? options.jobs : static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));

  // The workers load (about 20 ms each, mostly HDF5's shared libraries) while the corpus is listed.
  std::unique_ptr<ProcessPool> workers = start_read_workers(options, jobs);
  // Absolute from here on: messages name files unambiguously, and the catalog stores every path
  // relative to this root (storage/catalog.h), whatever the working directory.
  const std::string root_abs = std::filesystem::absolute(options.root).lexically_normal().string();
  PatsCorpusListing listing = list_pats_corpus(root_abs);
  const CatalogIngestRecord record{options.shard.label(), corpus_listing_hash(listing, root_abs),
                                   "hop=" + std::to_string(options.hop)};
  listing = listing_shard(listing, options.shard, root_abs);
  check_catalog_for_ingest(options.db_path, root_abs);
  Catalog catalog = Catalog::open(options.db_path);
  catalog.begin_ingest(root_abs, record);
  const auto catalogued = catalog.file_stamps();
  log_debug("ingest: " + std::to_string(listing.items.size()) + " interval files to check in " + options.root +
           " (" + std::to_string(catalogued.size()) + " already catalogued, " + counted(jobs, "job") + ")");

  std::unique_ptr<ProgressBar> progress;
  if (options.progress) progress = std::make_unique<ProgressBar>("ingest", listing.items.size());
  CatalogWriterNode writer(catalog, options.hop, options.batch_size, progress.get(), listing.failures.size());
  const IntervalReadNode reader(&catalogued, options.hop);
  workers = ready_or_null(std::move(workers));
  std::optional<IntervalWorkerReadNode> worker_reader;
  if (workers) worker_reader.emplace(*workers, &catalogued, options.hop);
  const auto since_start = [&] {
    char ms[32];
    std::snprintf(ms, sizeof ms, "%.1f ms", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return std::string(ms);
  };
  log_debug("ingest: reading with " + std::to_string(jobs) + (workers ? " worker processes" : " threads in this process") +
            ", ready after " + since_start());

  // Messages carry a range of the listing's items, not one: each message costs the graph a task
  // and often a thread wake-up, which on a 2-core VM measured as much as a tenth of a file's read
  // time. Small corpora get single items, so every job still has work.
  const std::size_t per_message =
      std::clamp<std::size_t>(listing.items.size() / (jobs * kMessagesInFlightPerJob * 4), 1, kMaxItemsPerMessage);
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs);
    tbb::flow::graph g;
    std::size_t next = 0;
    tbb::flow::input_node<ItemRange> source(g, [&](tbb::flow_control& fc) -> ItemRange {
      if (next >= listing.items.size()) {
        fc.stop();
        return {};
      }
      const ItemRange range{next, std::min(listing.items.size(), next + per_message)};
      next = range.end;
      return range;
    });
    tbb::flow::limiter_node<ItemRange> in_flight(g, kMessagesInFlightPerJob * jobs);
    // read_validate: in worker processes (an async_node over ingest_worker/interval_worker_read_node: its
    // body hands the items to the pool and returns; the pool's dispatcher thread puts the outcomes
    // back once the last one is in), or in this process (nodes/interval_read_node).
    using AsyncRead = tbb::flow::async_node<ItemRange, Outcomes>;
    using ThreadRead = tbb::flow::function_node<ItemRange, Outcomes>;
    std::optional<AsyncRead> read_in_workers;
    std::optional<ThreadRead> read_in_threads;
    tbb::flow::receiver<ItemRange>* read_validate_in = nullptr;
    tbb::flow::sender<Outcomes>* read_validate_out = nullptr;
    if (workers) {
      read_in_workers.emplace(g, tbb::flow::unlimited, [&](const ItemRange& range, AsyncRead::gateway_type& gateway) {
        gateway.reserve_wait();
        try {
          (*worker_reader)(std::span(listing.items).subspan(range.begin, range.end - range.begin),
                           [&gateway](Outcomes outcomes) {
                             gateway.try_put(outcomes);
                             gateway.release_wait();
                           });
        } catch (...) {  // nothing was handed over, so nothing will be delivered
          gateway.release_wait();
          throw;
        }
      });
      read_validate_in = &*read_in_workers;
      read_validate_out = &tbb::flow::output_port<0>(*read_in_workers);  // its successors hang on its port
    } else {
      read_in_threads.emplace(g, jobs, [&](const ItemRange& range) {
        Outcomes outcomes;
        for (std::size_t i = range.begin; i < range.end; ++i) outcomes.push_back(reader(listing.items[i]));
        return outcomes;
      });
      read_validate_in = &*read_in_threads;
      read_validate_out = &*read_in_threads;
    }
    tbb::flow::function_node<Outcomes, tbb::flow::continue_msg> catalog_writer(
        g, tbb::flow::serial, [&writer](Outcomes outcomes) {
          for (auto& outcome : outcomes) writer(std::move(outcome));
          return tbb::flow::continue_msg{};
        });
    // Leaving this scope by an exception (the writer's database failed) must not leave the pool's
    // callbacks pointing at the destroyed nodes: wait for the replies first.
    struct DrainFirst {
      ProcessPool* pool;
      ~DrainFirst() {
        if (pool) pool->drain();
      }
    } drain_first{workers.get()};
    tbb::flow::make_edge(source, in_flight);
    tbb::flow::make_edge(in_flight, *read_validate_in);
    tbb::flow::make_edge(*read_validate_out, catalog_writer);
    tbb::flow::make_edge(catalog_writer, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  writer.flush();
  if (progress) progress->finish();
  log_debug("ingest: every file read and written after " + since_start());

  const IngestTally& tally = writer.tally();
  IngestReport report;
  report.failures = listing.failures;
  for (auto& f : report.failures) f.stage = "corpus_listing";
  report.failures.insert(report.failures.end(), tally.failures.begin(), tally.failures.end());
  report.failures.insert(report.failures.end(), options.upstream_failures.begin(), options.upstream_failures.end());
  report.notes = tally.notes;
  // In file order, not in the order the jobs happened to finish: the same corpus gives the same
  // report (--json, the failures listed on stderr) whatever --jobs.
  std::sort(report.failures.begin(), report.failures.end(), [](const CatalogFailure& a, const CatalogFailure& b) {
    return std::tie(a.path, a.interval_id, a.reason) < std::tie(b.path, b.interval_id, b.reason);
  });
  std::sort(report.notes.begin(), report.notes.end(), [](const IngestNote& a, const IngestNote& b) {
    return std::tie(a.path, a.interval_id, a.note) < std::tie(b.path, b.interval_id, b.note);
  });
  report.intervals_ok = tally.catalogued + tally.unchanged;
  report.intervals_unchanged = tally.unchanged;
  report.intervals_failed = report.failures.size();
  report.intervals_skipped = listing.skipped_ids.size();
  report.transform_rows_without_file = listing.transform_rows_without_file;
  report.shard = options.shard.label();
  report.jobs = jobs;
  report.read_in_workers = workers != nullptr;

  catalog.finish_ingest(tally.good_ids, report.failures,
                        {{"corpus_root", root_abs}, {"hop", std::to_string(options.hop)}});
  report.segments = catalog.segment_count();
  report.speakers = catalog.speakers().size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace zsm
