#include "ingest_worker/interval_worker_read_node.h"

#include <atomic>
#include <exception>
#include <memory>
#include <optional>
#include <utility>

#include "core/error.h"
#include "ingest_worker/protocol.h"

namespace zsm {
namespace {

// The outcomes of one range, filled by the dispatcher thread's callbacks (and by the node's body
// for items it could not hand over); whoever fills the last one delivers them.
struct Pending {
  IntervalWorkerReadNode::Outcomes outcomes;
  std::atomic<std::size_t> left;
  IntervalWorkerReadNode::Deliver deliver;
  void fill(std::size_t k, IntervalOutcome outcome) {
    outcomes[k] = std::move(outcome);
    if (left.fetch_sub(1, std::memory_order_acq_rel) == 1) deliver(std::move(outcomes));
  }
};

}  // namespace

IntervalOutcome outcome_of_reply(const PatsWorkItem& item, ProcessPool::Reply reply) {
  using Failure = ProcessPool::Failure;
  if (!reply.ok) {
    if (reply.failure == Failure::kWorkerDied || reply.failure == Failure::kTimedOut)
      return failed_outcome(item, IntervalWorkerReadNode::kName,
                            "could not be read: " + reply.error +
                                "; the HDF5 reader crashed or hung on this file, which is probably damaged");
    return failed_outcome(item, IntervalWorkerReadNode::kName,
                          "was not read: " + reply.error + "; rerun ingest (what is catalogued is kept)");
  }
  try {
    IntervalOutcome out = decode_outcome(reply.payload);
    if (out.interval.interval_id != item.interval_id || out.interval.path != item.path)
      return failed_outcome(item, IntervalWorkerReadNode::kName,
                            "ingest worker protocol: the answer was for " + out.interval.path + ", not this file; rerun ingest");
    return out;
  } catch (const Error& e) {
    return failed_outcome(item, IntervalWorkerReadNode::kName, e.what());
  }
}

void IntervalWorkerReadNode::operator()(std::span<const PatsWorkItem> items, Deliver deliver) const {
  const std::size_t n = items.size();
  if (n == 0) {
    deliver({});
    return;
  }
  auto pending = std::make_shared<Pending>();
  pending->outcomes.resize(n);
  pending->left = n;
  pending->deliver = std::move(deliver);
  std::size_t handed = 0;
  try {
    for (; handed < n; ++handed) {
      const PatsWorkItem& item = items[handed];
      IntervalReadRequest request{item, std::nullopt, hop_};
      if (catalogued_)
        if (auto it = catalogued_->find(item.interval_id); it != catalogued_->end()) request.stamp = it->second;
      pool_.submit(encode_request(request), [&item, pending, k = handed](ProcessPool::Reply reply) {
        pending->fill(k, outcome_of_reply(item, std::move(reply)));
      });
    }
  } catch (const std::exception& e) {  // out of memory: the rest fail, the graph is not left waiting
    for (std::size_t k = handed; k < n; ++k)
      pending->fill(k, failed_outcome(items[k], kName, std::string("was not read: ") + e.what()));
  }
}

}  // namespace zsm
