#pragma once
// What reading one PATS interval gave: the message between the read/validate nodes and the
// catalog writer node of the ingest graph.
#include <string>
#include <vector>

#include "storage/catalog.h"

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

}  // namespace zsm
