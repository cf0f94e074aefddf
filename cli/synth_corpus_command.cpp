// zsm-pipeline synth-corpus: writes the synthetic PATS-layout corpus with known styles
// (docs/synthetic-corpus.md) and its manifests.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "synth/synthetic_corpus.h"

namespace zsm::cli {

void add_synth_corpus_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "synth-corpus",
      "Write a synthetic corpus in the PATS layout: espeak-ng speech, gestures made from content and known\n"
      "speaker styles, every PATS key, manifests (speakers.csv, style_params.csv, counterfactuals.csv) and\n"
      "counterfactual ground truth for the evaluation pairs. Same seed, same h5 datasets byte for byte.");
  auto opts = std::make_shared<synth::SynthCorpusOptions>();
  auto json = std::make_shared<bool>(false);
  auto no_audio = std::make_shared<bool>(false);
  cmd->add_option("--out", opts->out_dir, "Output folder: new, empty, or an earlier synthetic corpus (replaced: its files this one does not write are removed)")->required();
  cmd->add_option("--speakers", opts->speakers, "Number of speakers")->capture_default_str()->check(CLI::Range(2, 899));
  cmd->add_option("--unseen", opts->unseen, "How many of them are unseen (held out of training), chosen by the seed")
      ->capture_default_str()
      ->check(at_least_zero());
  cmd->add_option("--minutes-per-speaker", opts->minutes_per_speaker, "Minutes of speech per speaker")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 120.0));
  cmd->add_option("--seed", opts->seed, "Seed of styles, content and splits")->capture_default_str()->check(seed_number());
  cmd->add_option("--targets-per-condition", opts->targets_per_condition,
                  "Evaluation pairs per test interval of a seen speaker: this many seen and as many unseen targets")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  cmd->add_option("--threads", opts->threads, "Worker threads (0: all cores)")->capture_default_str()->check(thread_count(true));
  cmd->add_flag("--video", opts->video, "Also write raw/<speaker>_cropped/<interval>.mp4 (the figure, H.264 + AAC)");
  cmd->add_flag("--no-audio-files", *no_audio, "Do not write raw/<speaker>_cropped/<interval>.mp3 (the h5 files are written anyway)");
  cmd->add_flag("--manifests-only", opts->manifests_only,
                "Write only the manifests (speech is still synthesized to know interval lengths); no h5, mp3, mp4");
  cmd->add_flag("--json", *json, "Print a JSON summary on stdout");
  cmd->callback([opts, json, no_audio, &exit_status] {
    synth::SynthCorpusOptions o = *opts;
    o.audio_files = !*no_audio;
    o.progress = log_level() != LogLevel::kQuiet;
    try {  // counts and lengths that do not fit together: the flags' fault (exit 2)
      synth::validate_synth_corpus_options(o);
    } catch (const Error& e) {
      throw CLI::ValidationError(e.what());
    }
    const synth::SynthCorpusReport r = synth::generate_synthetic_corpus(o);
    if (r.stale_files_removed)
      log_info("synth-corpus: removed " + counted(r.stale_files_removed, "file") + " of the earlier corpus in " + o.out_dir +
               " that this one does not have");
    std::ostringstream msg;
    msg.setf(std::ios::fixed);
    msg.precision(1);
    msg << "synth-corpus: wrote " << r.intervals << " intervals (" << r.audio_seconds / 60 << " min, " << r.frames
        << " frames) of " << r.speakers << " speakers (" << r.unseen_speakers << " unseen), " << r.counterfactuals
        << " counterfactuals, " << r.audio_files << " mp3, " << r.videos << " mp4 to " << o.out_dir << " in "
        << r.wall_seconds << " s";
    log_info(msg.str());
    if (*json) {
      nlohmann::json j = {{"ok", true},
                          {"out", o.out_dir},
                          {"seed", o.seed},
                          {"speakers", r.speakers},
                          {"unseen_speakers", r.unseen_speakers},
                          {"intervals", r.intervals},
                          {"frames", r.frames},
                          {"audio_seconds", r.audio_seconds},
                          {"counterfactuals", r.counterfactuals},
                          {"audio_files", r.audio_files},
                          {"videos", r.videos},
                          {"wall_seconds", r.wall_seconds},
                          {"stale_files_removed", r.stale_files_removed},
                          {"manifests", r.manifests}};
      std::cout << json_text(j, 2) << '\n';
    }
    exit_status = kExitOk;
  });
}

}  // namespace zsm::cli
