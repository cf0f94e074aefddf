#pragma once
// Flow-graph node "read_validate" in worker processes: a range of PatsWorkItems -> their
// IntervalOutcomes, in the items' order, passed on once the last one is in. The body of ingest's
// async_node (pipeline/ingest_graph): it hands each item to the zsm-ingest-worker processes of a
// core/process_pool as an IntervalReadRequest (ingest_worker/protocol.h, with the catalog's stamp
// of the interval when there is one) and returns at once. The pool's dispatcher thread turns each
// reply into the item's outcome (outcome_of_reply); whoever fills the last outcome of the range (a
// reply, or the body for items it could not hand over) delivers them all, once. Each range is its
// own fan-in, so ranges complete in any order. The outcomes are those nodes/interval_read_node
// gives in this process, except where a worker crashed, hung or broke the protocol.
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/process_pool.h"
#include "nodes/interval_outcome.h"
#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

class IntervalWorkerReadNode {
 public:
  static constexpr const char* kName = "read_validate";
  using Outcomes = std::vector<IntervalOutcome>;
  // Called once per range with its outcomes, on the pool's dispatcher thread or the caller's.
  using Deliver = std::function<void(Outcomes)>;

  // `pool` (started) and `catalogued` (the catalog's stamps before this run; may be null: everything
  // is new) must outlive every delivery.
  IntervalWorkerReadNode(ProcessPool& pool, const std::unordered_map<std::string, CatalogFileStamp>* catalogued,
                         std::size_t hop)
      : pool_(pool), catalogued_(catalogued), hop_(hop) {}

  // `items` must stay valid until `deliver` has been called. An item that cannot be handed to the
  // pool (out of memory) fails; throws only when the range's own state cannot be allocated, before
  // anything is handed over, and `deliver` is then never called.
  void operator()(std::span<const PatsWorkItem> items, Deliver deliver) const;

 private:
  ProcessPool& pool_;
  const std::unordered_map<std::string, CatalogFileStamp>* catalogued_;
  std::size_t hop_;
};

// What a worker's reply about `item` says, or why there is none: its decoded outcome, or a kFailed
// one saying that the worker crashed or hung on the file (probably damaged), that the file was not
// read (rerun ingest), or that the reply does not decode or is about another file.
IntervalOutcome outcome_of_reply(const PatsWorkItem& item, ProcessPool::Reply reply);

}  // namespace zsm
