#include "nodes/interval_read_node.h"

#include <vector>

#include "core/error.h"
#include "storage/file_stamp.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {

IntervalOutcome IntervalReadNode::operator()(const PatsWorkItem& item) const {
  IntervalOutcome out = outcome_for(item);
  const auto fail = [&](const std::string& reason) {
    mark_failed(out, item, kName, reason);
    return out;
  };
  try {
    const FileStamp file = stamp_file(item.path);
    out.interval.size_bytes = file.size_bytes;
    out.interval.mtime_ns = file.mtime_ns;
    out.interval.content_hash = file.content_hash;
    if (catalogued_) {
      auto it = catalogued_->find(item.interval_id);
      if (it != catalogued_->end() && stamp_unchanged(it->second, item, file, hop_)) {
        out.kind = IntervalOutcome::Kind::kUnchanged;
        out.interval.notes = it->second.notes;
        out.notes = split_catalog_notes(it->second.notes);
        return out;
      }
    }
    // Shapes and finiteness straight from the bytes (no data copied out). A required key that does
    // not read fails the interval (the first, in key order; then damaged root attributes); an
    // optional one is left out with a note "text/tokens unreadable, left out: ...".
    const PatsImageFacts facts = probe_pats_image(item.path, file.bytes.data(), file.bytes.size());
    for (const auto& rule : kPatsKeyRules)
      if (rule.required)
        for (const auto& [key, problem] : facts.unreadable)
          if (key == rule.key) return fail(problem);
    if (!facts.attributes_problem.empty()) return fail(facts.attributes_problem);
    const auto v = validate_pats_facts(facts, item.end_time - item.start_time);
    if (!v.ok()) return fail(v.reason());
    out.kind = IntervalOutcome::Kind::kCatalogued;
    out.notes = v.notes;
    out.interval.frames = v.frames;
    out.interval.covered_frames = v.covered_frames;
    out.interval.frames_without_pose = v.frames_without_pose;
    out.interval.text_frames = v.text_frames;
    out.interval.has_pose = v.has_pose;
    out.interval.has_log_mel_400 = v.has_log_mel_400;
    out.interval.has_log_mel_512 = v.has_log_mel_512;
    out.interval.has_bert = v.has_bert;
    out.interval.has_tokens = v.has_tokens;
    out.interval.notes = join_catalog_notes(v.notes);
    return out;
  } catch (const InputError& e) {
    return fail(e.problem());
  } catch (const std::exception& e) {
    return fail(std::string("cannot be read: ") + e.what());
  }
}

}  // namespace zsm
