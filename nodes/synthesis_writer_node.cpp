#include "nodes/synthesis_writer_node.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>

#include "nodes/synthesized_interval.h"
#include "storage/pats_h5.h"

namespace zsm {

const char* synthesis_stage_name(SynthesisStage stage) {
  switch (stage) {
    case SynthesisStage::kNone: return "";
    case SynthesisStage::kSource: return "source";
    case SynthesisStage::kStyle: return "style";
    case SynthesisStage::kModel: return "model";
    case SynthesisStage::kWrite: return "write";
  }
  return "";
}

SynthesisOutcome SynthesisWriterNode::operator()(const SynthesisResult& result) const {
  const SynthesisInput& in = result.input;
  SynthesisOutcome o;
  o.job = in.job;
  o.failed = in.failed;
  o.reason = in.reason;
  o.note = in.note;
  o.source_frames = in.source.frames();
  if (in.failed != SynthesisStage::kNone) return o;
  // A style scaled far out of the bank's range (--style-scale 1e20) overflows the generator: such
  // poses are no result, and ingest would refuse the file.
  const auto& g = result.generated.values;
  if (std::any_of(g.begin(), g.end(), [](float v) { return !std::isfinite(v); })) {
    o.failed = SynthesisStage::kModel;
    o.reason = in.job.out_path + ": not written: the generated poses hold NaN or infinite values (style scale " +
               format_style_scale(in.job.style_scale) + ": is the style far outside the bank's?)";
    return o;
  }
  try {
    SynthesisProvenance p;
    p.source_interval = in.job.source_id;
    p.source_speaker = in.job.source_speaker;
    p.source_path = in.job.source_path;
    p.style_spec = in.job.style_spec;
    p.style_scale = in.job.style_scale;
    p.checkpoint_hash = settings_.checkpoint_hash;
    p.checkpoint_config = settings_.checkpoint_config;
    p.windowing = settings_.windowing;
    p.note = in.note;
    const PatsInterval file = make_synthesized_interval(in.source, result.generated, settings_.joints, p);
    const auto parent = std::filesystem::path(in.job.out_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    write_pats_interval(in.job.out_path, file);
    o.ok = true;
    o.frames = result.generated.rows;
  } catch (const std::exception& e) {
    o.failed = SynthesisStage::kWrite;
    o.reason = in.job.out_path + ": not written: " + e.what();
  }
  return o;
}

}  // namespace zsm
