#include "nodes/synthesis_read_node.h"

#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {

SynthesisInput SynthesisReadNode::read_one(const SynthesisJob& job) const {
  SynthesisInput in;
  in.job = job;
  try {
    // A damaged key the model does not read is left out of the output, as ingest left it out.
    std::vector<std::pair<std::string, std::string>> left_out;
    in.source = read_pats_interval_leaving_out(job.source_path, pats_keys_the_model_ignores(), left_out);
    for (auto& unusable : leave_out_unusable_keys(in.source)) left_out.push_back(std::move(unusable));
    for (const auto& [key, problem] : left_out) in.note += (in.note.empty() ? "" : "; ") + left_out_note(key, problem);
    if (!in.source.pose_data) throw InputError(job.source_path, "missing key pose/data (the output is placed in the source's pixel frame)");
    if (job.source_frames != 0 && in.source.frames() != job.source_frames)
      throw InputError(job.source_path, "has " + std::to_string(in.source.frames()) + " pose frames, the catalog " +
                                            std::to_string(job.source_frames) + " for interval " + job.source_id +
                                            ": the file changed since it was catalogued; re-run `zsm-pipeline ingest`");
    in.content = extract_interval_features(in.source, config_, job.source_path);
    in.content.interval_id = job.source_id;
    in.content.speaker = job.source_speaker;
    in.content.pose = Array2D<float>();  // the source's pose never reaches the model
    const std::size_t frames = in.content.text.rows, pose_frames = in.source.frames();
    if (frames == 0) throw InputError(job.source_path, "text/bert has no rows: nothing to synthesize");
    if (frames < pose_frames)
      in.note += std::string(in.note.empty() ? "" : "; ") + "text/bert covers " + std::to_string(frames) + " of " + std::to_string(pose_frames) +
                " pose frames: synthesized the first " + std::to_string(frames);
  } catch (const std::exception& e) {
    in.failed = SynthesisStage::kSource;
    in.reason = e.what();
    return in;
  }
  try {
    in.style = style_(job);
  } catch (const std::exception& e) {
    in.failed = SynthesisStage::kStyle;
    in.reason = e.what();
  }
  return in;
}

SynthesisInputBatch SynthesisReadNode::operator()(const std::vector<SynthesisJob>& jobs) const {
  SynthesisInputBatch out;
  out.reserve(jobs.size());
  for (const auto& job : jobs) out.push_back(read_one(job));
  return out;
}

}  // namespace zsm
