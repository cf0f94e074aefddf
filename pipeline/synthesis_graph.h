#pragma once
// Many (source interval, style) pairs synthesized as one oneTBB flow graph:
//
//   synthesis_jobs (input_node: consecutive jobs grouped into batches of `batch_pairs`)
//     -> in_flight_limit (limiter_node: at most 2 * jobs batches in the graph)
//     -> synthesis_read (concurrency `jobs`: source file, content inputs, style)  nodes/synthesis_read_node
//     -> synthesis_inference (serial: the batch's windows through the model)     nodes/synthesis_inference_node
//     -> synthesis_writer (serial: HDF5, temp name + rename)                     nodes/synthesis_writer_node
//
// One pair at a time (`synthesize --source`) is the same graph with one job, so both give the same
// files. A failing pair is recorded in its outcome (stage + reason) and the rest go on.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "nodes/synthesis_job.h"
#include "nodes/synthesis_read_node.h"

namespace zsm {

class ZsmstmRunner;

struct SynthesisGraphOptions {
  std::size_t jobs = 1;          // concurrency of the read node
  std::size_t batch_pairs = 8;   // pairs per inference batch
  std::size_t max_windows = 32;  // windows per generate_batch call
  bool progress = true;
  bool warn_failures = true;     // a warning per failed pair as it fails (a batch); false: the caller says it
};

struct SynthesisReport {
  std::vector<SynthesisOutcome> outcomes;  // in job order
  std::size_t ok = 0, failed = 0;
  std::size_t frames = 0;  // synthesized, over all pairs
  double seconds = 0;
};

// Runs every job; throws only for programming errors (bad options).
SynthesisReport run_synthesis_graph(const ZsmstmRunner& runner, std::vector<SynthesisJob> jobs, const SynthesisStyleFn& style,
                                    const SynthesisGraphOptions& options);

// "segment 64, warm-up 16, cross-fade 16, hop 32" for the runner's model (the windowing attribute).
std::string synthesis_windowing_text(const ZsmstmRunner& runner);

// {ok (true: no pair failed, as in every command's --json), written, failed, frames, seconds,
// outputs: [{source, style, style_scale, out, ok, stage, reason, note,
// frames, source_frames}]}.
nlohmann::json synthesis_report_json(const SynthesisReport& report);

}  // namespace zsm
