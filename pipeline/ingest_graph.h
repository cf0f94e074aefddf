#pragma once
// `zsm-pipeline ingest` of a PATS-layout folder as a oneTBB flow graph:
//
//   interval_source (input_node: the CSV rows joined with the files, storage/pats_corpus_listing)
//     -> in_flight_limit (limiter_node: at most kInFlightPerJob * jobs intervals between source
//        and writer; the writer's completions decrement it: back-pressure)
//     -> read_validate (function_node, concurrency `jobs`: nodes/interval_read_node)
//     -> catalog_writer (function_node, serial: nodes/catalog_writer_node, one transaction per batch)
//
// The rawingest path calls run_pats_ingest on the PATS folder it writes.
#include <cstddef>
#include <string>
#include <vector>

#include "nodes/catalog_writer_node.h"
#include "storage/catalog.h"

namespace zsm {

struct IngestOptions {
  std::string root;     // PATS folder: cmu_intervals_df.csv, processed/, missing_intervals.h5
  std::string db_path;  // catalog; created when missing
  std::size_t jobs = 0;  // read/validate concurrency (and TBB threads); 0 = all cores
  std::size_t hop = kDefaultSegmentHop;  // frames between segment starts
  std::size_t batch_size = 64;           // outcomes per SQLite transaction
  bool progress = true;                  // progress bar (tty) or log lines on stderr
};

inline constexpr std::size_t kInFlightPerJob = 4;

struct IngestReport {
  std::size_t intervals_ok = 0;         // in the catalog after this run (read now or unchanged)
  std::size_t intervals_unchanged = 0;  // of those, skipped as unchanged since the last run
  std::size_t intervals_failed = 0;
  std::size_t intervals_skipped = 0;    // listed in missing_intervals.h5
  std::size_t transform_rows_without_file = 0;
  std::size_t segments = 0;             // in the catalog
  std::size_t speakers = 0;             // in the catalog
  std::size_t jobs = 0;                 // concurrency used
  double seconds = 0;                   // wall time of the run
  std::vector<CatalogFailure> failures;
  std::vector<IngestNote> notes;        // absent optional keys, per interval read this run
};

// Throws InputError when `root` is not a PATS folder (no cmu_intervals_df.csv) or the catalog
// cannot be opened; every problem with an interval is recorded in the report instead.
IngestReport run_pats_ingest(const IngestOptions& options);

}  // namespace zsm
