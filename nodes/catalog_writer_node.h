#pragma once
// Flow-graph node "catalog_writer": IntervalOutcome -> (nothing). The only node that writes the
// catalog; runs serially. Buffers outcomes and writes them in batches of `batch_size`, one SQLite
// transaction per batch (an interval's row and its segments always in the same one), so a killed
// run leaves whole batches only. Keeps the tally of the run.
#include <cstddef>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/log.h"
#include "nodes/interval_outcome.h"
#include "storage/catalog.h"

namespace zsm {

struct IngestNote {
  std::string interval_id, path, note;
};

struct IngestTally {
  std::size_t catalogued = 0;  // read and written this run
  std::size_t unchanged = 0;   // already in the catalog
  std::vector<CatalogFailure> failures;
  std::vector<IngestNote> notes;
  std::unordered_set<std::string> good_ids;  // catalogued + unchanged
};

class CatalogWriterNode {
 public:
  static constexpr const char* kName = "catalog_writer";

  // `progress` may be null. `catalog` and `progress` must outlive the node. `earlier_failures`
  // (found before any file was read, e.g. CSV rows without a file) only add to the progress status.
  CatalogWriterNode(Catalog& catalog, std::size_t hop, std::size_t batch_size, ProgressBar* progress = nullptr,
                    std::size_t earlier_failures = 0);

  void operator()(IntervalOutcome outcome);
  // Writes what is buffered (call once the graph is done).
  void flush();

  const IngestTally& tally() const { return tally_; }

 private:
  Catalog& catalog_;
  std::size_t hop_;
  std::size_t batch_size_;
  ProgressBar* progress_;
  std::size_t earlier_failures_;
  CatalogBatch batch_;
  std::size_t buffered_ = 0;
  IngestTally tally_;
};

}  // namespace zsm
