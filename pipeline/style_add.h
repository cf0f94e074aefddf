#pragma once
// `zsm-pipeline style add`: zero-shot enrolment. The style vectors of one speaker's segments, read
// straight from a folder (pipeline/speaker_folder.h: a PATS folder or a raw speaker folder), through
// a trained checkpoint's style encoder, into a style bank. Nothing is catalogued and nothing is
// trained. The speaker is "seen" only when the checkpoint trained on that name, "unseen" otherwise.
// All the work is done before the bank is touched, and the speaker is written in one transaction:
// a failure leaves the bank as it was (and no bank file when there was none).
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace zsm {

struct StyleAddOptions {
  std::string bank_path, model_path, speaker, from_dir;
  std::size_t hop = 10;     // segment hop, as ingest cuts the catalog's segments (its --hop)
  std::size_t batch = 32;   // segments per style-encoder call
  bool replace = false;     // replace a speaker of that name already in the bank
};

struct StyleAddReport {
  std::string bank, speaker, condition, origin, checkpoint_hash, style_modalities;
  std::size_t segments = 0, style_dim = 0;
  std::size_t segments_without_text = 0;  // left out: text/bert ends before them
  bool replaced = false;
  std::vector<std::string> problems;  // files of the folder that could not be used
  double seconds = 0;
};

// InputError naming the file at fault: checkpoint, folder, bank of another checkpoint, a speaker of
// that name already in the bank (without `replace`).
StyleAddReport run_style_add(const StyleAddOptions& options);

nlohmann::json style_add_report_json(const StyleAddReport& r);

}  // namespace zsm
