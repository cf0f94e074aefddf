#include "nodes/style_bank_writer_node.h"

#include "core/error.h"

namespace zsm {

StyleBankWriterNode::StyleBankWriterNode(StyleBank& bank, StyleBankModel model, std::map<std::string, StyleSpeakerPlan> plan,
                                         std::size_t vectors_per_transaction, ProgressBar* progress)
    : bank_(bank),
      model_(std::move(model)),
      plan_(std::move(plan)),
      vectors_per_transaction_(vectors_per_transaction ? vectors_per_transaction : 1),
      progress_(progress) {
  for (const auto& [speaker, p] : plan_) {
    auto& r = tally_.speakers[speaker];
    r.speaker = speaker;
    r.condition = p.condition;
    r.source_segments = p.source_segments;
  }
}

void StyleBankWriterNode::operator()(StyleBuildVectors in) {
  std::map<std::string, std::size_t> counts;
  for (auto& v : in.vectors) {
    auto it = open_.find(v.speaker);
    if (it == open_.end()) {
      const auto plan = plan_.find(v.speaker);
      if (plan == plan_.end()) throw Error("style bank writer: speaker " + v.speaker + " is not in the plan");
      StyleBankSpeakerRecord r;
      r.speaker = v.speaker;
      r.condition = plan->second.condition;
      r.origin = plan->second.origin;
      r.source_segments = plan->second.source_segments;
      it = open_.emplace(v.speaker, std::move(r)).first;
    }
    ++counts[v.speaker];
    it->second.vectors.push_back({std::move(v.interval_id), std::move(v.split), v.first_frame, std::move(v.values)});
  }
  for (const auto& f : in.failures) {
    auto& r = tally_.speakers[f.speaker];
    r.segments_failed += f.segments;
    r.problems.push_back(f.reason);
    log_warn("style build: " + f.reason);
    counts[f.speaker] += f.segments;
  }
  std::size_t n = 0;
  for (const auto& [speaker, c] : counts) {
    arrived(speaker, c);
    n += c;
  }
  if (progress_) progress_->advance(n);
  if (complete_vectors_ >= vectors_per_transaction_) flush();
}

void StyleBankWriterNode::arrived(const std::string& speaker, std::size_t segments) {
  const std::size_t total = (arrived_[speaker] += segments);
  const auto plan = plan_.find(speaker);
  if (plan == plan_.end() || total < plan->second.source_segments) return;
  auto it = open_.find(speaker);
  if (it == open_.end()) {  // every segment failed: nothing to write
    tally_.speakers[speaker].problems.push_back("no segment of " + speaker + " could be read");
    return;
  }
  complete_vectors_ += it->second.vectors.size();
  complete_.push_back(std::move(it->second));
  open_.erase(it);
}

void StyleBankWriterNode::flush() {
  if (complete_.empty()) return;
  bank_.put_speakers(model_, complete_);
  ++tally_.transactions;
  for (const auto& r : complete_) {
    auto& t = tally_.speakers[r.speaker];
    t.vectors = r.vectors.size();
    t.written = true;
    tally_.vectors_written += r.vectors.size();
    log_debug("style build: wrote " + r.speaker + " (" + std::to_string(r.vectors.size()) + " vectors)");
  }
  complete_.clear();
  complete_vectors_ = 0;
}

}  // namespace zsm
