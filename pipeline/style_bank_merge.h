#pragma once
// `zsm-pipeline style merge`: the banks of the N shards of one sharded style build (`style build
// --shard I/N`, pipeline/style_build_graph.h) made into one bank equal to a whole build of the
// same selection with the same checkpoint: the same speakers (condition, origin, segment and
// source counts, mean, spread) and vectors (interval, first frame, split, values). Vector ids are
// the new bank's own (they name rows of one bank file only). Every speaker's mean and spread are
// computed again over all of its shards' vectors.
//
// Refused, with an InputError naming the file, before anything is written:
//   - a file that is not a style bank, or a bank that is not a shard (a whole build, `style add`);
//   - an incomplete shard (its build was killed or is still running: rerun it, it completes);
//   - shards of another partition (N differs) or another build (another selection: catalog,
//     options or checkpoint), a shard given twice (the same I in two files), a missing shard;
//   - `out` being one of the shards;
//   - `out` being a bank with a speaker the shards do not hold (a `style add` enrolment, another
//     build's bank): replacing it would lose that speaker. A rerun of the merge replaces its own.
// The merged bank is written beside `out` under a temporary name and renamed over it when
// complete (its rows file, pipeline/style_bank_rows.h, rewritten), so a killed merge leaves `out`
// as it was.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace zsm {

struct StyleBankMergeReport {
  std::string out, checkpoint_hash, style_modalities;
  std::size_t shards = 0, speakers = 0, vectors = 0, style_dim = 0;
  std::size_t segments_failed = 0;  // in the shards' builds (their logs name them)
};

StyleBankMergeReport merge_style_bank_shards(const std::vector<std::string>& shard_paths, const std::string& out_path);

nlohmann::json style_bank_merge_json(const StyleBankMergeReport& report);

}  // namespace zsm
