#pragma once
// The intervals of a PATS-layout folder (docs/pats-format.md): the rows of cmu_intervals_df.csv
// (and of cmu_intervals_df_transforms.csv when present) joined with the files found under
// processed/<speaker>/<interval_id>.h5, less the ids listed in missing_intervals.h5.
//
// - A CSV row whose file exists: an item to read.
// - A CSV row with no file, a file with no CSV row, an unparseable CSV row, an id listed twice:
//   failures, each with the file and a reason a person can act on.
// - An id in missing_intervals.h5 (with a CSV row or a file): skipped, not failed.
// - cmu_intervals_df_transforms.csv: rows already in cmu_intervals_df.csv are ignored; rows
//   whose file exists are items; rows without a file are PATS' pseudo-speakers
//   ("lec_cosmic|mirror"), which are made on the fly from the original interval and ship no file:
//   they are counted in `transform_rows_without_file` and are neither failed nor skipped.
#include <cstddef>
#include <string>
#include <vector>

#include "core/work_shard.h"
#include "storage/catalog.h"

namespace zsm {

struct PatsWorkItem {
  std::string interval_id, speaker, split, path;
  double start_time = 0, end_time = 0;
};

struct PatsCorpusListing {
  std::vector<PatsWorkItem> items;        // sorted by speaker, interval id
  std::vector<CatalogFailure> failures;
  std::vector<std::string> skipped_ids;   // in missing_intervals.h5
  std::size_t transform_rows_without_file = 0;
};

inline constexpr const char* kIntervalsCsvName = "cmu_intervals_df.csv";
inline constexpr const char* kTransformsCsvName = "cmu_intervals_df_transforms.csv";
inline constexpr const char* kMissingIntervalsName = "missing_intervals.h5";

// Throws InputError when `root` has no cmu_intervals_df.csv or it lacks a required column.
PatsCorpusListing list_pats_corpus(const std::string& root);

// A hash of everything `listing` says (every item's id, speaker, split, times and path relative
// to `root`; the failures; the skipped ids; the transform rows without file), whatever their
// order: the shards of one ingest saw the same corpus when theirs are equal.
std::string corpus_listing_hash(const PatsCorpusListing& listing, const std::string& root);

// The part of `listing` that `shard` owns: the items, failures and skipped ids by interval id (a
// failure without one by its path relative to `root`); the transform-row count goes to shard 0.
PatsCorpusListing listing_shard(const PatsCorpusListing& listing, const WorkShard& shard, const std::string& root);

}  // namespace zsm
