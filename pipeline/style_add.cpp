#include "pipeline/style_add.h"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/text_case.h"
#include "model/zsmstm_runner.h"
#include "pipeline/speaker_folder_styles.h"
#include "pipeline/style_build_graph.h"
#include "pipeline/style_bank_rows.h"
#include "storage/style_bank.h"

namespace zsm {

namespace fs = std::filesystem;

namespace {

void check_bank_before_work(const StyleAddOptions& o, const StyleBankModel& model, const std::string& speaker, bool& replaced) {
  if (!fs::exists(o.bank_path)) return;
  const StyleBank bank = StyleBank::open_read_only(o.bank_path);
  bank.require_model(model.checkpoint_hash, model.style_modalities);
  bank.require_not_shard("style add");
  const auto have = bank.speaker_entry(speaker);  // a damaged one is replaced, not refused
  if (!have) return;
  if (!o.replace)
    throw InputError(o.bank_path, "already holds a speaker " + speaker + " (" + have->condition + ", from " + have->origin +
                                      "); pass --replace to overwrite it, or `style remove` it first");
  replaced = true;
}

}  // namespace

StyleAddReport run_style_add(const StyleAddOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const ZsmstmRunner runner(o.model_path);
  const CheckpointInfo& info = runner.info();
  const StyleBankModel model{info.content_hash, style_modalities_to_string(info.style_modalities), runner.style_dim()};
  StyleAddReport r;
  r.bank = o.bank_path;
  r.checkpoint_hash = model.checkpoint_hash;
  r.style_modalities = model.style_modalities;
  r.style_dim = model.style_dim;
  if (!o.speaker.empty()) check_bank_before_work(o, model, o.speaker, r.replaced);

  SpeakerFolderStyles styles = speaker_folder_styles(runner, o.from_dir, o.speaker, o.hop, o.batch);
  const SpeakerFolderSegments& folder = styles.folder;
  r.speaker = o.speaker.empty() ? folder.speaker : o.speaker;
  if (o.speaker.empty()) check_bank_before_work(o, model, r.speaker, r.replaced);
  r.problems = folder.problems;
  for (const auto& p : r.problems) log_warn("style add: " + p);
  // --replace swaps the bank's speaker for this folder's: not for the part of it that could be
  // read, which would lose the enrolment the bank has without a word beyond a warning.
  if (r.replaced && !r.problems.empty())
    throw InputError(o.from_dir, "has " + counted(r.problems.size(), "problem") + " (the first: " + r.problems.front() + "): the bank's " +
                                     r.speaker + " is kept as it was; fix them and run again, or `style remove " + r.speaker +
                                     "` first to enrol what can be read");
  const auto seen = training_speakers(info);
  r.condition = seen.count(r.speaker) ? "seen" : "unseen";
  r.origin = fs::absolute(o.from_dir).lexically_normal().string();
  r.segments = folder.segments.size();
  r.segments_without_text = folder.segments_without_text;
  if (r.segments_without_text > 0)
    log_info("style add: " + counted(r.segments_without_text, "segment") + " left out (text/bert ends before them in " +
             counted(folder.intervals_with_short_text, "interval") + "): the style encoder reads text");
  log_info("style add: " + counted(r.segments, "segment") + " of " + r.speaker + " from " + o.from_dir + " (" + r.condition +
           " by checkpoint " + model.checkpoint_hash + ")");

  StyleBankSpeakerRecord record;
  record.speaker = r.speaker;
  record.condition = r.condition;
  record.origin = r.origin;
  record.source_segments = folder.segments.size();
  for (std::size_t i = 0; i < folder.segments.size(); ++i)
    record.vectors.push_back({folder.segments[i].interval_id, folder.segments[i].split, folder.first_frames[i],
                              std::move(styles.vectors[i])});
  StyleBank bank = StyleBank::open(o.bank_path);
  bank.require_model(model.checkpoint_hash, model.style_modalities);  // again: a writer may have filled it meanwhile
  bank.require_not_shard("style add");
  bank.put_speakers(model, {record});
  StyleBankRows::refresh(bank);  // so that the next segment query maps the rows file
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json style_add_report_json(const StyleAddReport& r) {
  return {{"bank", r.bank},
          {"speaker", r.speaker},
          {"condition", r.condition},
          {"origin", r.origin},
          {"checkpoint_hash", r.checkpoint_hash},
          {"style_modalities", r.style_modalities},
          {"style_dim", r.style_dim},
          {"segments", r.segments},
          {"segments_without_text", r.segments_without_text},
          {"replaced", r.replaced},
          {"problems", r.problems},
          {"seconds", r.seconds},
          {"ok", r.problems.empty()}};
}

}  // namespace zsm
