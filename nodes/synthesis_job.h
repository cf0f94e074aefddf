#pragma once
// The messages of the synthesis graph (pipeline/synthesis_graph.h): one (source interval, style)
// pair as a job, what the read node makes of it, what inference adds, and the outcome.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "core/array2d.h"
#include "core/pats_interval.h"

namespace zsm {

struct SynthesisJob {
  std::size_t index = 0;       // position in the request (pairs CSV row order)
  std::string source_id;       // catalog interval id
  std::string source_speaker;
  std::string source_path;     // the interval's file (catalog.resolve_path)
  std::size_t source_frames = 0;  // its pose frames as catalogued (0: not checked): another file there now is refused
  std::string style_spec;      // as given ("oliver*0.7+seth*0.3", "#42", "folder DIR")
  double style_scale = 1.0;
  std::string out_path;        // the file to write
};

// Where a pair failed, for the report (and for a caller to decide on); `reason` is for people.
enum class SynthesisStage { kNone, kSource, kStyle, kModel, kWrite };
const char* synthesis_stage_name(SynthesisStage stage);  // "", "source", "style", "model", "write"

// One pair after the read node: the source file's keys, the model's content inputs, the style.
struct SynthesisInput {
  SynthesisJob job;
  SynthesisStage failed = SynthesisStage::kNone;
  std::string reason;
  PatsInterval source;
  IntervalFeatures content;  // text and mel rows only are used (content.pose is never read)
  std::vector<float> style;
  std::string note;          // e.g. "text/bert covers 120 of 149 pose frames: synthesized the first 120"
};

// After inference: the generated joint subset (frames, 2J) in pose/normalize units.
struct SynthesisResult {
  SynthesisInput input;
  Array2D<float> generated;
};

struct SynthesisOutcome {
  SynthesisJob job;
  bool ok = false;
  SynthesisStage failed = SynthesisStage::kNone;
  std::string reason;
  std::string note;
  std::size_t frames = 0;         // synthesized
  std::size_t source_frames = 0;  // pose frames of the source
};

// A group of consecutive jobs that go through inference together (one generate_batch stream).
using SynthesisInputBatch = std::vector<SynthesisInput>;
using SynthesisResultBatch = std::vector<SynthesisResult>;

}  // namespace zsm
