#include "nodes/catalog_writer_node.h"

namespace zsm {

CatalogWriterNode::CatalogWriterNode(Catalog& catalog, std::size_t hop, std::size_t batch_size, ProgressBar* progress,
                                     std::size_t earlier_failures)
    : catalog_(catalog),
      hop_(hop),
      batch_size_(batch_size == 0 ? 1 : batch_size),
      progress_(progress),
      earlier_failures_(earlier_failures) {}

void CatalogWriterNode::operator()(IntervalOutcome outcome) {
  switch (outcome.kind) {
    case IntervalOutcome::Kind::kCatalogued:
      ++tally_.catalogued;
      tally_.good_ids.insert(outcome.interval.interval_id);
      for (const auto& note : outcome.notes)
        tally_.notes.push_back({outcome.interval.interval_id, outcome.interval.path, note});
      batch_.clear_failures_of_ids.push_back(outcome.interval.interval_id);
      batch_.intervals.push_back(std::move(outcome.interval));
      ++buffered_;
      break;
    case IntervalOutcome::Kind::kUnchanged:
      ++tally_.unchanged;
      for (const auto& note : outcome.notes)
        tally_.notes.push_back({outcome.interval.interval_id, outcome.interval.path, note});
      tally_.good_ids.insert(outcome.interval.interval_id);
      break;
    case IntervalOutcome::Kind::kFailed:
      tally_.failures.push_back(outcome.failure);
      // A file that was good and now fails leaves the catalog.
      batch_.remove_interval_ids.push_back(outcome.failure.interval_id);
      batch_.failures.push_back(std::move(outcome.failure));
      ++buffered_;
      break;
  }
  if (progress_) progress_->advance(1, std::to_string(earlier_failures_ + tally_.failures.size()) + " failed");
  if (buffered_ >= batch_size_) flush();
}

void CatalogWriterNode::flush() {
  if (buffered_ == 0) return;
  catalog_.write_batch(batch_, hop_);
  batch_ = CatalogBatch{};
  buffered_ = 0;
}

}  // namespace zsm
