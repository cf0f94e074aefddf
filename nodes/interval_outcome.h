#pragma once
// What reading one PATS interval gave: the message between the read/validate nodes and the
// catalog writer node of the ingest graph.
#include <string>
#include <utility>
#include <vector>

#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

struct IntervalOutcome {
  enum class Kind {
    kCatalogued,  // read, valid: `interval` is to be written
    kUnchanged,   // same file (size, mtime, hash), CSV row and hop as in the catalog: nothing to write
    kFailed,      // `failure` says why
  };
  Kind kind = Kind::kFailed;
  CatalogInterval interval;  // interval_id, speaker and path are set for every kind
  CatalogFailure failure;
  std::vector<std::string> notes;  // "missing key text/bert": absent optional keys (also when unchanged)
};

// An outcome of `item` with the interval's identity (id, speaker, split, path, times) set, as every
// kind has it; the kind is still to be decided.
inline IntervalOutcome outcome_for(const PatsWorkItem& item) {
  IntervalOutcome out;
  out.interval.interval_id = item.interval_id;
  out.interval.speaker = item.speaker;
  out.interval.split = item.split;
  out.interval.path = item.path;
  out.interval.start_time = item.start_time;
  out.interval.end_time = item.end_time;
  return out;
}

// Makes `out` (an outcome of `item`) a failure of node `stage` with `reason`.
inline void mark_failed(IntervalOutcome& out, const PatsWorkItem& item, std::string stage, std::string reason) {
  out.kind = IntervalOutcome::Kind::kFailed;
  out.failure = {item.interval_id, item.speaker, item.path, std::move(reason), std::move(stage)};
}

// The kFailed outcome of `item`: node `stage` failed with `reason`.
inline IntervalOutcome failed_outcome(const PatsWorkItem& item, std::string stage, std::string reason) {
  IntervalOutcome out = outcome_for(item);
  mark_failed(out, item, std::move(stage), std::move(reason));
  return out;
}

}  // namespace zsm
