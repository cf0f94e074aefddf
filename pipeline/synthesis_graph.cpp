#include "pipeline/synthesis_graph.h"

#include <oneapi/tbb/flow_graph.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/log.h"
#include "model/interval_synthesis.h"
#include "model/zsmstm_runner.h"
#include "nodes/synthesis_inference_node.h"
#include "nodes/synthesis_writer_node.h"

namespace zsm {

std::string synthesis_windowing_text(const ZsmstmRunner& runner) {
  const auto w = default_windowing(static_cast<std::size_t>(runner.info().config.segment_frames));
  return "segment " + std::to_string(w.segment) + ", warm-up " + std::to_string(w.warmup) + ", cross-fade " +
         std::to_string(w.crossfade) + ", hop " + std::to_string(w.hop());
}

SynthesisReport run_synthesis_graph(const ZsmstmRunner& runner, std::vector<SynthesisJob> jobs, const SynthesisStyleFn& style,
                                    const SynthesisGraphOptions& options) {
  namespace flow = tbb::flow;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t concurrency = std::max<std::size_t>(1, options.jobs);
  const std::size_t batch_pairs = std::max<std::size_t>(1, options.batch_pairs);

  SynthesisWriterSettings settings;
  settings.joints = runner.info().joints;
  settings.checkpoint_hash = runner.info().content_hash;
  settings.checkpoint_config = runner.info().config.name;
  settings.windowing = synthesis_windowing_text(runner);
  const SynthesisReadNode read_body(runner.info().config, style);
  const SynthesisInferenceNode inference_body(runner, options.max_windows);
  const SynthesisWriterNode writer_body(settings);

  std::unique_ptr<ProgressBar> progress;
  if (options.progress && jobs.size() > 1) progress = std::make_unique<ProgressBar>("synthesize", jobs.size());
  SynthesisReport report;
  std::size_t next = 0;
  {
    flow::graph g;
    flow::input_node<std::vector<SynthesisJob>> source(g, [&](tbb::flow_control& fc) -> std::vector<SynthesisJob> {
      if (next >= jobs.size()) {
        fc.stop();
        return {};
      }
      const std::size_t end = std::min(jobs.size(), next + batch_pairs);
      std::vector<SynthesisJob> batch(std::make_move_iterator(jobs.begin() + static_cast<std::ptrdiff_t>(next)),
                                      std::make_move_iterator(jobs.begin() + static_cast<std::ptrdiff_t>(end)));
      next = end;
      return batch;
    });
    flow::limiter_node<std::vector<SynthesisJob>> in_flight(g, 2 * concurrency);
    flow::function_node<std::vector<SynthesisJob>, SynthesisInputBatch> read(g, concurrency, read_body);
    flow::function_node<SynthesisInputBatch, SynthesisResultBatch> inference(g, flow::serial, inference_body);
    flow::function_node<SynthesisResultBatch, flow::continue_msg> writer(g, flow::serial, [&](const SynthesisResultBatch& batch) {
      for (const auto& r : batch) {
        SynthesisOutcome o = writer_body(r);
        if (!o.ok && options.warn_failures) log_warn(std::string("synthesize: ") + o.job.source_id + " in style " + o.job.style_spec + ": " + o.reason);
        if (progress) progress->advance(1, o.ok ? "" : "failed: " + o.job.source_id);
        report.outcomes.push_back(std::move(o));
      }
      return flow::continue_msg{};
    });
    flow::make_edge(source, in_flight);
    flow::make_edge(in_flight, read);
    flow::make_edge(read, inference);
    flow::make_edge(inference, writer);
    flow::make_edge(writer, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  if (progress) progress->finish();
  std::sort(report.outcomes.begin(), report.outcomes.end(),
            [](const SynthesisOutcome& a, const SynthesisOutcome& b) { return a.job.index < b.job.index; });
  for (const auto& o : report.outcomes) {
    (o.ok ? report.ok : report.failed) += 1;
    report.frames += o.frames;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

nlohmann::json synthesis_report_json(const SynthesisReport& r) {
  nlohmann::json outputs = nlohmann::json::array();
  for (const auto& o : r.outcomes)
    outputs.push_back({{"source", o.job.source_id},
                       {"style", o.job.style_spec},
                       {"style_scale", o.job.style_scale},
                       {"out", o.job.out_path},
                       {"ok", o.ok},
                       {"stage", synthesis_stage_name(o.failed)},
                       {"reason", o.reason},
                       {"note", o.note},
                       {"frames", o.frames},
                       {"source_frames", o.source_frames}});
  return {{"ok", r.failed == 0}, {"written", r.ok},        {"failed", r.failed},
          {"frames", r.frames},    {"seconds", r.seconds}, {"outputs", outputs}};
}

}  // namespace zsm
