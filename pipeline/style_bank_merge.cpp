#include "pipeline/style_bank_merge.h"

#include <filesystem>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/output_over_input.h"
#include "core/work_shard.h"
#include "pipeline/style_bank_rows.h"
#include "storage/style_bank.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

struct Shard {
  std::string path;
  StyleBank bank;
  StyleBankBuildRecord record;
  WorkShard shard;
};

Shard open_shard(const std::string& path) {
  StyleBank bank = StyleBank::open_read_only(path);
  auto record = bank.build_record();
  if (!record)
    throw InputError(path, "is not a shard of a sharded style build (a whole build or `style add` wrote it); merge only the "
                           "banks of one `style build --shard I/N` run");
  if (!record->complete)
    throw InputError(path, "is an incomplete shard: its build (shard " + record->shard +
                               ") did not finish, it was killed or is still running; re-run the same `zsm-pipeline style build "
                               "... --bank " + path + " --shard " + record->shard + "`, which completes it");
  WorkShard shard;
  try {
    shard = parse_work_shard(record->shard, {});
  } catch (const Error& e) {
    throw InputError(path, std::string("records a shard that is not I/N (") + e.what() + ")");
  }
  return {path, std::move(bank), std::move(*record), shard};
}

// Every shard of the same build as the first one (the same selection), each index once, none missing.
void check_shards_belong_together(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  std::vector<std::pair<std::string, WorkShard>> partition;
  for (const Shard& s : shards) {
    if (s.record.selection != first.record.selection)
      throw InputError(s.path, "is a shard of another style build than " + first.path + " (" + s.record.settings + "; theirs " +
                                   first.record.settings + "; or another checkpoint, or the catalog changed between the runs): "
                                   "merge only the shards of one build");
    partition.emplace_back(s.path, s.shard);
  }
  require_whole_partition(partition, "style build");
}

}  // namespace

StyleBankMergeReport merge_style_bank_shards(const std::vector<std::string>& shard_paths, const std::string& out_path) {
  if (shard_paths.empty()) throw Error("style merge: no shard banks given");
  std::error_code ec;
  for (const auto& p : shard_paths)
    if (same_file(p, out_path)) throw InputError(out_path, "is one of the shards given (" + p + "); choose another --out");
  // Replaced only when it is a bank (a typo never loses a catalog), and only by a merge that holds
  // all of its speakers (a rerun of the merge): a bank with speakers the shards lack (`style add`
  // enrolments, another build) is not lost to a mistyped --out.
  std::vector<StyleBankSpeaker> earlier_speakers;
  std::string earlier_checkpoint;
  if (fs::exists(out_path, ec)) {
    const StyleBank earlier = StyleBank::open_read_only(out_path);
    earlier_speakers = earlier.speakers();
    earlier_checkpoint = earlier.checkpoint_hash();
  }
  std::vector<Shard> shards;
  for (const auto& p : shard_paths) shards.push_back(open_shard(p));
  check_shards_belong_together(shards);

  // The model: that of the shards holding vectors (a shard may hold none); the selection's hash
  // covers it, so they agree.
  StyleBankModel model;
  for (const Shard& s : shards)
    if (!s.bank.checkpoint_hash().empty()) {
      model = {s.bank.checkpoint_hash(), s.bank.style_modalities(), s.bank.style_dim()};
      break;
    }
  if (model.checkpoint_hash.empty())
    throw InputError(shards.front().path, "and the other shards hold no style vectors (every segment failed, see their builds' "
                                          "logs): nothing to merge");

  // Every speaker of every shard's plan, with its vectors from the shards that have some.
  struct Speaker {
    StyleBankSpeakerRecord record;
    const Shard* condition_from = nullptr;
  };
  std::map<std::string, Speaker> speakers;
  StyleBankMergeReport report;
  for (const Shard& s : shards) {
    report.segments_failed += s.record.segments_failed;
    for (const auto& [name, entry] : s.record.plan) {
      auto& sp = speakers[name];
      if (!sp.condition_from) {
        sp.record.speaker = name;
        sp.record.condition = entry.condition;
        sp.record.origin = "catalog";
        sp.condition_from = &s;
      } else if (sp.record.condition != entry.condition) {
        throw InputError(s.path, "marks " + name + " " + entry.condition + ", " + sp.condition_from->path + " marks it " +
                                     sp.record.condition + ": the banks are damaged or of other builds");
      }
      sp.record.source_segments += entry.source_segments;
    }
  }
  if (!earlier_speakers.empty() && earlier_checkpoint != model.checkpoint_hash)
    throw InputError(out_path, "is a bank of another checkpoint (" + earlier_checkpoint + ", the shards' " + model.checkpoint_hash +
                                   "): the merge would replace it; give another --out, or remove the file first");
  // Lost: speakers the shards lack, and speakers `style add` enrolled (from a folder), whose vectors
  // the shards' catalog build would replace.
  std::vector<std::string> lost;
  for (const auto& s : earlier_speakers)
    if (!speakers.count(s.speaker) || s.origin != "catalog") lost.push_back(s.speaker);
  if (!lost.empty()) {
    std::string names;
    for (std::size_t i = 0; i < lost.size() && i < 5; ++i) names += (i ? ", " : "") + lost[i];
    if (lost.size() > 5) names += ", ...";
    throw InputError(out_path, "is a bank with " + std::to_string(lost.size()) + " speaker(s) the shards do not hold, or hold " +
                                   "from the catalog where this bank has them from `style add` (" + names +
                                   "): the merge would replace it and lose them; give another --out, or remove the file first");
  }
  std::map<std::string, std::vector<const Shard*>> holders;  // speaker -> the shards holding vectors of it
  for (const Shard& s : shards)
    for (const auto& present : s.bank.speakers()) {
      if (!speakers.count(present.speaker))
        throw InputError(s.path, "holds speaker " + present.speaker + ", which its build's plan does not list: the bank is damaged");
      holders[present.speaker].push_back(&s);
    }

  const std::string tmp = out_path + ".merging";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(tmp + suffix, ec);
  {
    StyleBank out = StyleBank::open(tmp);
    for (auto& [name, sp] : speakers) {  // one speaker's vectors in memory at a time
      for (const Shard* s : holders[name])
        for (auto& v : s->bank.vectors(name))
          sp.record.vectors.push_back({std::move(v.interval_id), std::move(v.split), v.first_frame, std::move(v.values)});
      if (sp.record.vectors.empty()) continue;  // no segment of it could be read in any shard
      report.vectors += sp.record.vectors.size();
      ++report.speakers;
      out.put_speakers(model, {sp.record});
      sp.record.vectors = {};
    }
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(out_path + suffix, ec);
  fs::rename(tmp, out_path);
  {
    const StyleBank merged = StyleBank::open(out_path);
    StyleBankRows::refresh(merged);
  }
  report.out = out_path;
  report.shards = shards.size();
  report.checkpoint_hash = model.checkpoint_hash;
  report.style_modalities = model.style_modalities;
  report.style_dim = model.style_dim;
  return report;
}

nlohmann::json style_bank_merge_json(const StyleBankMergeReport& r) {
  return {{"out", r.out},
          {"shards", r.shards},
          {"speakers", r.speakers},
          {"vectors", r.vectors},
          {"segments_failed", r.segments_failed},
          {"checkpoint_hash", r.checkpoint_hash},
          {"style_modalities", r.style_modalities},
          {"style_dim", r.style_dim}};
}

}  // namespace zsm
