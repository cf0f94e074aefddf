// zsm-pipeline train: the flags of the training job (pipeline/training_job.h), and its summary on
// stdout. Only speakers marked seen in <corpus_root>/manifests/speakers.csv (or --speakers-manifest)
// are trained on. Writes MODEL (one checkpoint file, rewritten after every epoch) and
// <MODEL without extension>.losses.csv (one row per epoch).
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/count_validators.h"
#include "core/error.h"
#include "core/fixed_decimals.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "model/data_parallel_launch.h"
#include "pipeline/training_job.h"

namespace zsm::cli {

namespace {

struct TrainArgs {
  TrainingJobOptions job;
  DataParallelFlags data_parallel;
  bool json = false;
};

// A figure, or null (JSON) / "-" (text) where it was not measured (no dev segments: NaN).
nlohmann::json figure_json(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

int run_train(TrainArgs& args) {
  args.job.data_parallel = resolve_data_parallel_options(args.data_parallel);
  const TrainingJobResult r = run_training_job(args.job);
  if (!r.wrote_outputs) return r.skipped_intervals.empty() ? kExitOk : kExitFailures;  // a data-parallel rank other than 0
  const auto fmt = [](double v, int digits) { return std::isfinite(v) ? fixed_decimals(v, digits) : std::string("-"); };
  const bool dev = std::isfinite(r.dev_l1);
  const std::string probe = "fader probe R^2 of the speaker style from h_content " + fmt(r.fader_r2_content, 3) + ", from h_style " +
                            fmt(r.fader_r2_style, 3) + " (" + counted(r.fader_probe_segments, "segment") +
                            (dev ? ")" : ", the training segments it was fitted on: no dev segments)");
  log_info("train: done in " + fmt(r.seconds, 1) + " s; " +
           (dev ? "dev L1 " + fmt(r.dev_l1, 3) + " (pose/normalize px) vs mean-pose baseline " + fmt(r.mean_pose_dev_l1, 3) + ", motion " +
                      fmt(r.dev_motion_ratio, 3) + "x the data's (acceleration " + fmt(r.dev_acceleration_ratio, 3) + "x, jerk " +
                      fmt(r.dev_jerk_ratio, 3) + "x); "
                : std::string("no dev segments: dev L1 and motion not measured; ")) +
           probe);
  log_info("train: wrote " + r.model + " (content hash " + r.hash + ") and " + r.losses_csv);
  const bool ok = r.skipped_intervals.empty();
  // The summary's figures, in the order the text lists them (NaN: not measured).
  const std::pair<const char*, double> figures[] = {{"dev_l1", r.dev_l1},
                                                    {"mean_pose_dev_l1", r.mean_pose_dev_l1},
                                                    {"dev_motion_ratio", r.dev_motion_ratio},
                                                    {"dev_acceleration_ratio", r.dev_acceleration_ratio},
                                                    {"dev_jerk_ratio", r.dev_jerk_ratio},
                                                    {"fader_r2_content", r.fader_r2_content},
                                                    {"fader_r2_style", r.fader_r2_style}};
  if (args.json) {
    nlohmann::json j{{"ok", ok},          {"model", r.model},       {"hash", r.hash},
                     {"seconds", r.seconds}, {"losses", r.losses_csv}, {"skipped_intervals", r.skipped_intervals},
                     {"fader_probe_segments", r.fader_probe_segments}};
    for (const auto& [name, value] : figures) j[name] = figure_json(value);
    std::cout << json_text(j) << std::endl;
  } else {
    std::cout << "model " << r.model << "\nhash " << r.hash << "\n";
    for (const auto& [name, value] : figures) std::cout << name << " " << fmt(value, 4) << "\n";
    std::cout << "seconds " << fmt(r.seconds, 1) << "\nlosses " << r.losses_csv << "\n";
  }
  return ok ? kExitOk : kExitFailures;
}

}  // namespace

void add_train_command(CLI::App& app, int& exit_status) {
  auto all_args = std::make_shared<TrainArgs>();
  TrainingJobOptions* args = &all_args->job;
  DataParallelFlags* dp = &all_args->data_parallel;
  auto* cmd = app.add_subcommand(
      "train",
      "Train ZS-MSTM on a catalog's seen speakers. Writes MODEL (one checkpoint file: weights, config, joints,\n"
      "normalisation statistics, training manifest, content hash; rewritten after every epoch) and\n"
      "MODEL-without-extension.losses.csv (per epoch: step, l_rec, l_adv, l_dis, dis_r2, lambda, lr, dev_l1, dev_l1_mean_pose, l_motion, dev_motion_ratio, dev_acceleration_ratio, dev_jerk_ratio, seconds).");
  cmd->add_option("--db", args->db, "Catalog written by `zsm-pipeline ingest`")->required();
  cmd->add_option("--config", args->config, "cpu, paper, or a JSON file (copy configs/cpu.json and edit it)")->capture_default_str();
  cmd->add_option("--out", args->out, "Checkpoint file to write, e.g. models/cpu.zsm")->required();
  cmd->add_option("--epochs", args->epochs, "Epochs in total (default: the config's)")->check(at_least_one());
  cmd->add_option("--threads", args->threads, "libtorch threads (default: all cores)")->check(thread_count());
  cmd->add_option("--device", args->device, "cpu or cuda (cuda needs a libtorch built with CUDA)")
      ->check(CLI::IsMember({"cpu", "cuda"}))
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Continue the run saved in --out (same --config), up to --epochs");
  auto* modalities = cmd->add_option("--style-modalities", args->style_modalities,
                                     "Modalities the style encoder reads, comma-separated subset of text,speech,pose (the paper's "
                                     "ablations; with --resume, the checkpoint's)")
                         ->capture_default_str();
  auto* seed = cmd->add_option("--seed", args->seed, "Seed of initialisation, batch order and style partners (with --resume, the checkpoint's)")
                   ->capture_default_str()
                   ->check(seed_number());
  cmd->add_option("--corpus-root", args->corpus_root,
                  "Where the catalogued corpus is now, when it moved without its catalog (default: the folder ingest "
                  "recorded, else the same place relative to the catalog)");
  cmd->add_option("--speakers-manifest", args->speakers_manifest,
                  "speakers.csv (speaker,condition seen|unseen); default <corpus_root>/manifests/speakers.csv");
  cmd->add_option("--world-size", dp->world_size,
                  "Data-parallel: processes in the run (default: WORLD_SIZE, else SLURM_NTASKS inside srun, else 1: no network)");
  cmd->add_option("--rank", dp->rank, "Data-parallel: this process, 0..world size - 1 (default: RANK, else SLURM_PROCID inside srun, else 0)");
  cmd->add_option("--local-rank", dp->local_rank,
                  "Data-parallel: this process among its machine's, its GPU with --device cuda (default: LOCAL_RANK, else SLURM_LOCALID, else 0)");
  cmd->add_option("--master-addr", dp->master_addr, "Data-parallel: the address of rank 0's machine (default: MASTER_ADDR, else 127.0.0.1)");
  cmd->add_option("--master-port", dp->master_port, "Data-parallel: the port rank 0 serves the rendezvous on (default: MASTER_PORT, else 29500)");
  cmd->add_option("--dist-timeout", dp->timeout_seconds,
                  "Data-parallel: seconds to wait for the ranks to join, and for any collective (a rank that exits fails the others at once)")
      ->capture_default_str();
  cmd->add_flag("--json", all_args->json, "Print one JSON object on stdout (its figures null where not measured)");
  cmd->callback([all_args, modalities, seed, &exit_status] {
    all_args->job.style_modalities_given = modalities->count() > 0;
    all_args->job.seed_given = seed->count() > 0;
    exit_status = run_train(*all_args);
  });
}

}  // namespace zsm::cli
