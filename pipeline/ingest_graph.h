#pragma once
// `zsm-pipeline ingest` of a PATS-layout folder as a oneTBB flow graph:
//
//   interval_source (input_node: the CSV rows joined with the files, storage/pats_corpus_listing,
//        in messages of up to kMaxItemsPerMessage intervals)
//     -> in_flight_limit (limiter_node: at most kMessagesInFlightPerJob * jobs messages between
//        source and writer; the writer's completions decrement it: back-pressure)
//     -> read_validate: `jobs` zsm-ingest-worker processes (an async_node whose body is
//        ingest_worker/interval_worker_read_node, over core/process_pool; each worker runs
//        nodes/interval_read_node, see ingest_worker/), or, when `read_in` is kThreads or no worker
//        program can be started, a function_node of concurrency `jobs` running
//        nodes/interval_read_node in this process
//     -> catalog_writer (function_node, serial: nodes/catalog_writer_node, one transaction per batch)
//
// Why processes: HDF5 (Debian's thread-safe build) runs every call under one global lock, and the
// metadata parse of each file is about half of its read/validate time, so threads in one process
// do not scale (bench/ingest_bench measured 0.97x on 2 threads); each worker process has its own
// lock. A worker that crashes or hangs on a damaged file fails that interval only (the reason says
// so) and is replaced. The catalog is the same either way (tested).
//
// The rawingest path calls run_pats_ingest on the PATS folder it writes.
#include <cstddef>
#include <string>
#include <vector>

#include "core/work_shard.h"
#include "nodes/catalog_writer_node.h"
#include "storage/catalog.h"

namespace zsm {

struct IngestOptions {
  std::string root;     // PATS folder: cmu_intervals_df.csv, processed/, missing_intervals.h5
  std::string db_path;  // catalog; created when missing
  std::size_t jobs = 0;  // read/validate concurrency: worker processes (or threads); 0 = all cores
  std::size_t hop = kDefaultSegmentHop;  // frames between segment starts
  std::size_t batch_size = 64;           // outcomes per SQLite transaction
  bool progress = true;                  // progress bar (tty) or log lines on stderr
  enum class ReadIn { kWorkerProcesses, kThreads };
  ReadIn read_in = ReadIn::kWorkerProcesses;
  std::string worker_program;            // empty: locate_ingest_worker() (ingest_worker/program.h)
  std::size_t worker_timeout_seconds = 600;  // per file; a worker past it is stopped, the file fails
  std::size_t requests_per_worker = 0;      // files sent to a worker ahead of its answers; 0: the pool's default
  // The part of the corpus catalogued (core/work_shard.h): the intervals (and the listing's
  // failures and skipped ids) this shard owns; the catalog records the shard, the whole corpus'
  // listing hash and the settings, for `catalog merge` (storage/catalog_merge.h).
  WorkShard shard;
  // Failures of a step before this one (the raw-video conversion: videos that became no PATS
  // file): recorded in the catalog and the report with this run's own, and counted as failed.
  std::vector<CatalogFailure> upstream_failures;
};


// Messages between source and writer at a time, per job (the back-pressure bound), and the most
// intervals one message carries.
inline constexpr std::size_t kMessagesInFlightPerJob = 2;
inline constexpr std::size_t kMaxItemsPerMessage = 32;

struct IngestReport {
  std::size_t intervals_ok = 0;         // in the catalog after this run (read now or unchanged)
  std::size_t intervals_unchanged = 0;  // of those, skipped as unchanged since the last run
  std::size_t intervals_failed = 0;
  std::size_t intervals_skipped = 0;    // listed in missing_intervals.h5
  std::size_t transform_rows_without_file = 0;
  std::size_t segments = 0;             // in the catalog
  std::size_t speakers = 0;             // in the catalog
  std::string shard = "0/1";            // the shard catalogued, "I/N"
  std::size_t jobs = 0;                 // concurrency used
  bool read_in_workers = false;         // whether worker processes did the reading
  double seconds = 0;                   // wall time of the run
  std::vector<CatalogFailure> failures;  // sorted by path, then interval id
  std::vector<IngestNote> notes;        // absent optional keys, per interval read this run; by path
};

// Throws InputError unless `db_path` can take an ingest of the corpus at `corpus_root`: a folder, a
// file in a folder that does not exist, a file that is no catalog (a style bank), or the catalog of
// another corpus that is still there (ingest would replace its intervals: ids that pairs files and
// banks use would name other recordings) are refused. A catalog whose corpus is gone (moved) is
// taken over. Reads only; the raw ingest calls it before it converts anything.
void check_catalog_for_ingest(const std::string& db_path, const std::string& corpus_root);

// Throws InputError when `root` is not a PATS folder (no cmu_intervals_df.csv) or the catalog
// cannot be opened or is refused (check_catalog_for_ingest); every problem with an interval is
// recorded in the report instead.
IngestReport run_pats_ingest(const IngestOptions& options);

}  // namespace zsm
