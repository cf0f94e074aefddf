#pragma once
// `zsm-pipeline style build`: the style vectors of a catalog's segments into a style bank, as a
// oneTBB flow graph:
//
//   style_build_source (input_node: the catalog's segments with text (CatalogFilter::with_text), a few whole intervals per
//        job, about one style batch of segments; files found with Catalog::resolve_path)
//     -> in_flight_limit (limiter_node: at most kStyleJobsInFlight jobs between source and writer;
//        the writer's completions decrement it)
//     -> segment_features (concurrency `jobs`: load_interval_features once per interval,
//        slice_frames per segment)                                   nodes/segment_features_node
//     -> segment_style (serial: ZsmstmRunner::segment_styles in batches) nodes/segment_style_node
//     -> style_bank_writer (serial: complete speakers only, batched transactions)
//                                                                     nodes/style_bank_writer_node
//
// Rerunnable: a speaker already in the bank with the same checkpoint and the same number of
// catalog segments is skipped; one whose segments changed is rewritten. A killed run leaves whole
// speakers only, and a rerun completes the rest. A bank of another checkpoint is refused before
// anything is read.
//
// Sharded (`--shard I/N`, core/work_shard.h): the shard's segments are those of the intervals
// whose id hashes to I (as `ingest --shard`), into a bank of their own that records the shard,
// the hash of the whole selection and the shard's plan (StyleBankBuildRecord) and whether the run
// ended; `style merge` (pipeline/style_bank_merge.h) makes the N shard banks one bank equal to a
// whole build. A whole build into a shard's bank, or a shard into another bank, is refused.
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/work_shard.h"
#include "model/checkpoint_info.h"
#include "nodes/style_bank_writer_node.h"

namespace zsm {

struct StyleBuildOptions {
  std::string db_path, model_path, bank_path;
  std::string corpus_root;            // where the corpus is now, when it moved without its catalog
  std::vector<std::string> splits;    // empty = all
  std::vector<std::string> speakers;  // empty = all of the catalog
  std::size_t batch = 32;             // segments per segment_styles call
  std::size_t jobs = 2;               // concurrency of segment_features
  std::size_t vectors_per_transaction = 4096;
  bool progress = true;
  WorkShard shard;                    // whole by default
};

inline constexpr std::size_t kStyleJobsInFlight = 4;

struct StyleBuildReport {
  std::string bank, checkpoint_hash, style_modalities;
  std::string shard = "0/1";
  std::size_t style_dim = 0;
  std::vector<StyleSpeakerResult> speakers;  // built this run, by name
  std::vector<std::string> skipped;          // already in the bank with this model
  std::vector<std::string> replaced;         // "speaker: in the bank from N catalog segments, rebuilt from ... M"
  std::vector<std::string> problems;         // about the selection (unknown speakers, ...)
  std::size_t vectors_written = 0, segments_failed = 0, transactions = 0;
  std::size_t intervals_without_text = 0;    // catalog intervals left out: no text/bert (or no pose, mel)
  std::size_t segments_selected = 0;         // catalog segments text/bert covers wholly, of usable intervals
  std::size_t segments_without_text = 0;     // catalog segments left out for want of text
  double seconds = 0;
  bool ok() const;  // every selected speaker written whole, no problem
};

// Throws InputError for a missing catalog, checkpoint or bank of another model; every problem with
// a segment is recorded in the report instead.
StyleBuildReport run_style_build(const StyleBuildOptions& options);

nlohmann::json style_build_report_json(const StyleBuildReport& report);

}  // namespace zsm
