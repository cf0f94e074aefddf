#pragma once
// `zsm-pipeline train` as a job: which speakers (the seen ones of the speakers manifest), loading
// their catalogued train and dev intervals, the epochs of the model/trainer.h Trainer, the loss
// curves CSV and the checkpoint. Torch-free; the command line (cli/train_command.cpp) only parses
// the flags into TrainingJobOptions and prints the TrainingJobResult.
//
// Data-parallel (world size > 1, model/data_parallel_group.h): every rank runs this job on the same
// catalog, config and seed (a folder all ranks reach), trains on its part of every global batch
// and evaluates its part of the dev segments; rank 0 alone writes the checkpoint and the losses
// CSV and runs the fader probe, after the others have finished. A resume reads the checkpoint on
// every rank and continues at any world size.
#include <cstdint>
#include <string>
#include <vector>

#include "model/data_parallel_group.h"

namespace zsm {

struct TrainingJobOptions {
  std::string db;                      // catalog written by `zsm-pipeline ingest`
  std::string config = "cpu";          // cpu, paper or a JSON file
  std::string out;                     // checkpoint to write (rewritten after every epoch)
  std::string device = "cpu";          // cpu | cuda
  std::string style_modalities = "text,speech,pose";
  std::string speakers_manifest;       // default <corpus_root>/manifests/speakers.csv
  std::string corpus_root;             // where the corpus is now, when it moved without its catalog
  int epochs = -1;                     // total; < 0: the config's
  int threads = 0;                     // libtorch threads; 0: all cores
  bool resume = false;                 // continue the run saved in `out`
  std::uint64_t seed = 1;
  // Whether the caller gave them: --resume continues with the checkpoint's own, and refuses others.
  bool style_modalities_given = false, seed_given = false;
  DataParallelOptions data_parallel;   // world size 1: one process, no network
};

struct TrainingJobResult {
  bool wrote_outputs = true;           // false on data-parallel ranks other than 0 (the rest is then empty)
  std::string model, losses_csv;
  std::string hash;                    // the checkpoint's content hash
  double dev_l1 = 0, mean_pose_dev_l1 = 0;
  double dev_motion_ratio = 0, dev_acceleration_ratio = 0, dev_jerk_ratio = 0;  // the model's motion on dev over the data's
  double fader_r2_content = 0, fader_r2_style = 0;
  std::size_t fader_probe_segments = 0;
  double seconds = 0;
  std::vector<std::string> skipped_intervals;  // intervals that could not be read, with the reason
};

// <model without extension>.losses.csv
std::string losses_csv_path(const std::string& model);

// Throws InputError naming the file at fault (catalog, manifest, checkpoint) and Error otherwise.
TrainingJobResult run_training_job(const TrainingJobOptions& options);

}  // namespace zsm
