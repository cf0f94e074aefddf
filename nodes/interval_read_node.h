#pragma once
// Flow-graph node "read_validate": PatsWorkItem -> IntervalOutcome. Reads and stamps one interval
// file (storage/file_stamp: size, mtime, content hash), skips it when the catalog's stamp still
// holds (the same file, CSV row and hop), else probes the bytes as an HDF5 file image
// (probe_pats_image: metadata under HDF5's global lock, finiteness checked on the bytes in place,
// no dataset copied out) and validates the shapes and counts found.
// An optional key that is present but unreadable (wrong rank or type) is left out with a note; the
// same in a required key fails the interval. Never throws: every problem becomes a kFailed outcome
// naming the file and the reason.
// Safe to run concurrently (const, shares only read-only state; the read buffer is per thread).
#include <cstddef>
#include <string>
#include <unordered_map>

#include "nodes/interval_outcome.h"
#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

class IntervalReadNode {
 public:
  static constexpr const char* kName = "read_validate";

  // `catalogued`: the catalog's stamps before this run (may be null: everything is new). Must
  // outlive the node.
  IntervalReadNode(const std::unordered_map<std::string, CatalogFileStamp>* catalogued, std::size_t hop)
      : catalogued_(catalogued), hop_(hop) {}

  IntervalOutcome operator()(const PatsWorkItem& item) const;

 private:
  const std::unordered_map<std::string, CatalogFileStamp>* catalogued_;
  std::size_t hop_;
};

}  // namespace zsm
